// Error types of the core. Bad user input (malformed data files, invalid scene arrays, unknown
// names) throws InputError with a message meant for a Blender report; the bindings map it to
// ValueError. Bugs use assertions, not these.
#pragma once

#include <stdexcept>
#include <string>

namespace morpho {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// A Scene used against its concurrency contract (render/scene.h): an edit or a second render
// while it renders. Not bad data: the bindings map it to RuntimeError.
class BusyError : public std::runtime_error {
 public:
  explicit BusyError(const std::string& message) : std::runtime_error(message) {}
};

const char* version_string();

}  // namespace morpho
