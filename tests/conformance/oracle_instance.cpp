// tests/conformance/oracle_instance.cpp — oracle_instance.h.
#include "oracle_instance.h"

#include <memory>

namespace phong::conformance {

oracle::GlReference* glReference(std::string* why) {
  static std::string reason;
  static const std::unique_ptr<oracle::GlReference> reference = [] {
    oracle::GlOptions options;
    options.floatSampling = true;
    return oracle::GlReference::create(&reason, options);
  }();
  if (why) *why = reason;
  return reference.get();
}

}  // namespace phong::conformance
