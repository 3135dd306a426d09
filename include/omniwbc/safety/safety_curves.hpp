#pragma once
// Safety curves v_max(m): the largest speed at which a robot of reflected mass
// m may hit a body region with a given contact primitive (section 2.6.1).
// Shipped default: ISO/TS 15066 Annex A power and force limiting,
//   v_max = F_max / sqrt(mu k),  mu = (1/m_H + 1/m)^-1,
// with the quasi-static F_max of the table times `transient_factor` (1 by
// default: the quasi-static, conservative choice; ISO allows up to 2 for
// transient contact with some regions). A user may supply tabulated injury-data
// curves per primitive and region (docs/safety.md for the file format).
#include <string>
#include <vector>

#include "omniwbc/model/point_of_interest.hpp"

namespace omniwbc {

/// The ISO/TS 15066 body regions (robot-facts.md): F_max (N), k (N/m), m_H (kg).
struct BodyRegionLimits {
  BodyRegion region;
  double F_max, k, m_H;
};
/// One row per BodyRegion, in the enum's order.
const std::vector<BodyRegionLimits>& isoTs15066Regions();

class SafetyCurve {
 public:
  /// ISO/TS 15066 for a region (throws omniwbc::Error for a transient factor outside [1, 2]).
  static SafetyCurve iso(BodyRegion region, double transient_factor = 1.0);
  /// Tabulated: masses strictly increasing and positive, speeds positive and
  /// non-increasing; monotone cubic (Fritsch-Carlson) between the points; below
  /// the first mass the first speed; above the last, v_last sqrt(m_last / m)
  /// (the same kinetic energy). Throws omniwbc::Error naming `where` otherwise.
  static SafetyCurve table(std::vector<double> masses, std::vector<double> speeds, const std::string& where);

  /// v_max in m/s for a reflected mass in kg (m <= 0 or NaN: 0, the safe answer).
  double speed(double mass) const noexcept;

  std::string name, source;
  BodyRegion region = BodyRegion::Chest;
  ContactPrimitive primitive = ContactPrimitive::Any;

 private:
  bool is_iso_ = true;
  double F_ = 0, k_ = 0, m_H_ = 0;
  std::vector<double> m_, v_, slope_;
};

/// Curves looked up by (primitive, region): an exact primitive first, then Any.
class SafetyCurveSet {
 public:
  void add(SafetyCurve curve) { curves_.push_back(std::move(curve)); }
  /// nullptr if there is none.
  const SafetyCurve* find(ContactPrimitive primitive, BodyRegion region) const noexcept;
  const std::vector<SafetyCurve>& curves() const noexcept { return curves_; }

 private:
  std::vector<SafetyCurve> curves_;
};

/// Every ISO region as a curve for any primitive.
SafetyCurveSet isoTs15066Curves(double transient_factor = 1.0);

}  // namespace omniwbc
