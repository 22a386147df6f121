#include "cosim/components.hpp"

#include <stdexcept>

namespace cosim {

void KindRegistry::add(ComponentKind kind) {
  if (find(kind.name) != nullptr)
    throw std::logic_error("component kind `" + kind.name + "` is registered twice");
  kinds_.push_back(std::move(kind));
}

const ComponentKind* KindRegistry::find(const std::string& name) const {
  for (const auto& kind : kinds_)
    if (kind.name == name) return &kind;
  return nullptr;
}

std::vector<std::string> KindRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& kind : kinds_) out.push_back(kind.name);
  return out;
}

const KindRegistry& kind_registry() {
  static const KindRegistry registry = [] {
    KindRegistry r;
    register_builtin_kinds(r);
    return r;
  }();
  return registry;
}

}  // namespace cosim
