#include "fingering/simulate/driver.hpp"

namespace fingering::simulate {

void Driver::start(dem::Engine& e) {
  for (Hook* h : hooks_) h->start(e);
}

bool Driver::run(dem::Engine& e, std::int64_t end) {
  while (e.step_count() < end) {
    const std::int64_t next = e.step_count() + 1;
    for (Hook* h : hooks_) h->before_step(e);
    bool record = false;
    for (const Hook* h : hooks_) record = h->records(next) || record;
    e.step(record);
    bool stop = false;
    for (Hook* h : hooks_) stop = h->after_step(e) || stop;
    if (stop) return false;
  }
  return true;
}

}  // namespace fingering::simulate
