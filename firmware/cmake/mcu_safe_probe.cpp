// A translation unit that includes a host-only header of include/ismc (a run-time-sized robot description
// with std::string and std::vector). The firmware's ctest mcu_safe_check_rejects_host_headers runs the
// MCU-safe header check (check_mcu_safe.cmake) over it and expects the check to fail. Never compiled.
#include "ismc/model/description.hpp"

int main() { return 0; }
