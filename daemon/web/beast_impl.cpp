// The one translation unit that compiles Boost.Beast's implementation (see daemon/web/CMakeLists.txt).
#include <boost/beast/src.hpp>
