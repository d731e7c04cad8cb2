#pragma once
// For the benches that run a panel's loop on a thread of its own and measure from outside it:
// asking the loop for something (run there, the result handed back), and the end of a run.
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <future>
#include <thread>

namespace pb::bench {

// `f` run on `io`'s thread (where the runtime's state may be read), its result returned here.
template <class F>
auto on_loop(boost::asio::io_context& io, F f) {
  std::promise<decltype(f())> p;
  boost::asio::post(io, [&] { p.set_value(f()); });
  return p.get_future().get();
}

// The end of a run: `stop` (the runtime, the bridge) on the loop, then the loop let go and joined.
template <class Stop>
void stop_on_loop(boost::asio::io_context& io, boost::asio::executor_work_guard<boost::asio::io_context::executor_type>& work,
                  std::thread& loop, Stop stop) {
  on_loop(io, [&] {
    stop();
    work.reset();
    return 0;
  });
  loop.join();
}

}  // namespace pb::bench
