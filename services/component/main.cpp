// cosim-component: one component of a registered kind (cosim/components.hpp) as a lockstep
// DDS participant: `--component NAME` names it in the scenario.
#include "cosim/service_main.hpp"

int main(int argc, char** argv) { return cosim::run_component_service(argc, argv, "component"); }
