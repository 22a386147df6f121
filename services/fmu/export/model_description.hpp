#pragma once
// The modelDescription.xml of an exported model (FMI 2.0 co-simulation), from its table
// (exported_model.hpp: parameters, their defaults and ranges; which ports, under which
// names and value references) and the component kind's registration: each port's unit and
// description as the kind declares it, and its direct feedthrough (depends_on) as the
// ModelStructure's dependencies. Deterministic: the same inputs give the same text, whose
// hash is its GUID.
#include <string>

#include "cosim/components.hpp"
#include "fmu/export/exported_model.hpp"

namespace cosim::fmu_export {

struct ModelDescription {
  std::string xml;
  std::string guid;  ///< "{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}", a hash of the rest of `xml`
};

/// Throws std::runtime_error when the table and the kind's ports disagree: a port the kind
/// does not have, one of the kind's ports missing, or an input's start value that is not
/// the kind's default.
ModelDescription model_description(const Definition& definition, const ComponentKind& kind,
                                   const ComponentInterface& ports);

}  // namespace cosim::fmu_export
