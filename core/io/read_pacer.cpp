#include "io/read_pacer.hpp"

namespace pb {

double ReadPacer::drain_at(double now) const {
  if (interval_ <= 0 || !ever_ || now < last_) return now;
  const double due = last_ + interval_;
  return due > now ? due : now;
}

}  // namespace pb
