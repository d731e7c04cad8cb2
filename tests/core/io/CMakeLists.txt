foreach(unit number_text piecewise_linear axis_input switch_input encoder_input output_chain)
  pb_test(NAME test_${unit} SOURCES test_${unit}.cpp LIBS pb_core)
endforeach()
