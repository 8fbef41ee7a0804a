#pragma once
// How far a long job (evaluating, simulating, comparing) got, for a progress bar: phases, each
// with a known number of items. Every callback may be empty; `item` is called by one thread at a
// time.
#include <cstddef>
#include <functional>
#include <string_view>

namespace cbostm {

struct Progress {
  std::function<void(std::string_view phase, std::size_t total)> begin;
  std::function<void(std::string_view item)> item;
  std::function<void()> end;

  void begin_phase(std::string_view phase, std::size_t total) const {
    if (begin) begin(phase, total);
  }
  void done(std::string_view what) const {
    if (item) item(what);
  }
  void end_phase() const {
    if (end) end();
  }
};

}  // namespace cbostm
