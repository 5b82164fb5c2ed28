#pragma once
/// @file
/// Errors raised at the border (files, command line, serial link). Each kind maps to its own exit code of
/// the ismc program (docs/cli.md). Host-only (not MCU-safe): the control core never throws; the layers that
/// meet user input (run, analysis, io, pil and the programs) do.

#include <stdexcept>
#include <string>

namespace ismc {

enum class ErrorKind {
  usage = 2,        ///< bad command-line arguments or values
  bad_file = 3,     ///< a model, scenario or data file that does not parse or validate
  numerical = 4,    ///< a run stopped on a non-finite value or a singular matrix
  unreachable = 5,  ///< a target the robot cannot reach, or a search that did not converge
  output = 6,       ///< an output file could not be written
  firmware = 7,     ///< the firmware or its link failed (processor-in-the-loop)
};

/// An input that was refused. what() names where (file:line or option), what was expected and what came.
class InputError : public std::runtime_error {
 public:
  InputError(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const noexcept { return kind_; }
  int exit_code() const noexcept { return static_cast<int>(kind_); }

 private:
  ErrorKind kind_;
};

}  // namespace ismc
