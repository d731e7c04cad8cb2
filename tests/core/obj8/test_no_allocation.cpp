// The evaluation path allocates nothing (architecture: values on every change, at bus rate).
// Counts calls of the global operator new while evaluate_all / evaluate_changed run; its own
// executable, since it replaces operator new for the whole program.

#include "obj8_test_util.hpp"
#include "support/count_allocations.hpp"

namespace pb::obj8::test {
namespace {

TEST(Obj8NoAllocation, EvaluateAllAndChangedAllocateNothing) {
  std::string text;
  for (int i = 0; i < 200; ++i) {
    std::string d = "sim/d[" + std::to_string(i % 17) + "]";
    text += "ANIM_begin\nANIM_rotate_begin 0 0 1 " + d + "\nANIM_rotate_key 0 0\nANIM_rotate_key 1 90\nANIM_rotate_key 3 100\n"
            "ANIM_rotate_end\nANIM_keyframe_loop 2\nANIM_begin\nANIM_hide 0.5 1 " + d + "\nANIM_trans 0 0 0 1 1 1 0 1 " + d +
            "\nANIM_end\nANIM_end\n";
  }
  Scene s(text);
  ASSERT_TRUE(s.ok()) << s.messages();
  Evaluator ev(*s.model);
  std::vector<double> v(s.names.size(), 0.25);
  std::vector<DatarefId> all(s.names.size());
  for (DatarefId i = 0; i < all.size(); ++i) all[i] = i;

  pb::test::allocations::start();
  std::size_t reported = 0;
  for (int round = 0; round < 50; ++round) {
    for (auto& x : v) x += 0.1;
    ev.evaluate_all(v);
    ev.evaluate_all(std::span<const double>(v).first(v.size() / 2));  // the rest read 0 (R5): the checked path
    for (auto& x : v) x -= 0.07;
    reported += ev.evaluate_changed(all, v).size();
    DatarefId one[] = {static_cast<DatarefId>(round % all.size()), 12345, kNoDataref};
    v[one[0]] += 1;
    reported += ev.evaluate_changed(one, v).size();
    (void)ev.rotation_about(3, {0, 0, 1});
    (void)ev.visible(5);
  }
  const long allocated = pb::test::allocations::stop();
  EXPECT_EQ(allocated, 0);
  EXPECT_GT(reported, 0u) << "the loop did change something";
}

}  // namespace
}  // namespace pb::obj8::test
