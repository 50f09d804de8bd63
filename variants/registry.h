// Variants by name. Registration runs from each variant's translation unit through a
// function-local static registry (no static-initialisation-order trap); the variants are an
// OBJECT library so the linker keeps every registrar.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "variants/scheduler.h"
#include "variants/variant.h"

namespace hrad {

class VariantRegistry {
 public:
  using Factory = std::function<std::unique_ptr<Variant>()>;
  static bool Add(const std::string& name, Factory factory);
  // Null if no variant has that name.
  static std::unique_ptr<Variant> Create(const std::string& name);
  static std::vector<std::string> Names();  // sorted
};

// Schedulers by name, registered the same way.
class SchedulerRegistry {
 public:
  using Factory = std::function<std::unique_ptr<Scheduler>()>;
  static bool Add(const std::string& name, Factory factory);
  static std::unique_ptr<Scheduler> Create(const std::string& name);  // null if unknown
  static std::vector<std::string> Names();  // sorted
};

// For callers that validate configurations (the CLI, sweep configs).
std::vector<std::string> SchedulerNames();
// "" if `scheduler` can schedule `variant`; else why not (unknown scheduler, or one that
// does not schedule that variant, naming those it does).
std::string SchedulerRefuses(const std::string& scheduler, const std::string& variant);

#define HRAD_REGISTER_SCHEDULER(Type, name)                                   \
  static const bool hrad_registered_##Type = ::hrad::SchedulerRegistry::Add( \
      name, [] { return std::make_unique<Type>(); })

#define HRAD_REGISTER_VARIANT(Type, name)                           \
  static const bool hrad_registered_##Type = ::hrad::VariantRegistry::Add( \
      name, [] { return std::make_unique<Type>(); })

}  // namespace hrad
