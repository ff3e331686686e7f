// Names and descriptions: status codes, configurations and the P3P cases.
#include "pnpkit/pnpkit.hpp"

namespace pnpkit {

namespace {
struct StatusText {
  const char* name;
  const char* description;
};
// Indexed by the Status value.
constexpr StatusText kStatusText[kStatusCount] = {
    {"ok", "success"},
    {"null_pointer", "a required pointer argument is NULL"},
    {"invalid_count", "the number of points is not what this call needs"},
    {"not_finite", "the input contains a NaN or an infinity"},
    {"invalid_intrinsics", "the intrinsics are invalid: fx and fy must be positive"},
    {"invalid_tolerance", "the tolerance must be a positive finite number"},
    {"coincident_points", "two control points coincide"},
    {"coincident_rays", "two image rays coincide or are antipodal"},
    {"buffer_too_small", "a caller buffer is too small for the result"},
    {"invalid_input", "the input has a wrong shape or value, or missing or conflicting fields"},
    {"parse_error", "the input is not valid JSON"},
    {"degenerate_configuration", "the configuration has no finite answer for this request"},
    {"internal_error", "internal error in pnpkit; please report it"},
};
}  // namespace

const char* status_name(Status status) {
  const int i = static_cast<int>(status);
  return (i >= 0 && i < kStatusCount) ? kStatusText[i].name : "unknown";
}

const char* status_description(Status status) {
  const int i = static_cast<int>(status);
  return (i >= 0 && i < kStatusCount) ? kStatusText[i].description : "unknown status";
}

const char* point_configuration_name(PointConfiguration c) {
  switch (c) {
    case PointConfiguration::general: return "general";
    case PointConfiguration::collinear: return "collinear";
    case PointConfiguration::coincident: return "coincident";
    case PointConfiguration::coplanar: return "coplanar";
  }
  return "";
}

const char* ray_configuration_name(RayConfiguration c) {
  switch (c) {
    case RayConfiguration::general: return "general";
    case RayConfiguration::coplanar: return "coplanar";
    case RayConfiguration::coincident: return "coincident";
  }
  return "";
}

const char* case_name(P3PCase c) {
  switch (c) {
    case P3PCase::i: return "i";
    case P3PCase::ii: return "ii";
    case P3PCase::iii: return "iii";
    case P3PCase::iv: return "iv";
  }
  return "";
}

// Section 5.1: the conditions of each case, in their geometric form.
const char* case_meaning(P3PCase c) {
  switch (c) {
    case P3PCase::i: return "ray OM3 is not perpendicular to M1M2";
    case P3PCase::ii:
      return "ray OM3 is perpendicular to M1M2, and angles M1OM3 and M2OM3 are both acute or both obtuse";
    case P3PCase::iii:
      return "angles M1OM3 and M2OM3 are right angles, and angle M2M1M3 is not";
    case P3PCase::iv: return "angles M1OM3, M2OM3 and M2M1M3 are all right angles";
  }
  return "";
}

}  // namespace pnpkit
