// cosim-fmu: one component of kind fmu as a lockstep DDS participant (`--component NAME`),
// so that an FMU that crashes takes only its own process down, named as that component.
#include "cosim/service_main.hpp"

int main(int argc, char** argv) { return cosim::run_component_service(argc, argv, "fmu"); }
