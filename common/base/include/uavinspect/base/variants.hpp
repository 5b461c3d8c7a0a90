#pragma once
/// @file variants.hpp The choices a scenario makes among the laws and inspection rules. They
/// live below every component that branches on them (paper, planning, config), so the math does
/// not depend on the config schema.

namespace uavinspect {

enum class LawVariant {
  kPaperLiteral,     ///< eq. (15) as written: k_p M_V (C_V - p) - k_d v
  kPaperNormalised,  ///< k_p (C_V - p) - k_d v
  kComplete,         ///< the default law (docs/algorithm.md, "The complete law")
  kGreedy,           ///< baseline: nearest uninspected target in the own cell (comparison only)
  kCentralisedTour,  ///< baseline: offline min-max tours over all targets (comparison only)
};
enum class InspectionRule {
  kPaperHalfSquare,  ///< eq. (13) as written: 1/2 |qbar - p|^2 <= r  (distance <= sqrt(2 r))
  kRadius,           ///< |qbar - p| <= r
  /// Not the paper's: q itself must be seen by the UAV's camera (range band, incidence, field of
  /// view for the UAV's yaw and gimbal pitch, line of sight; camera.hpp, issue 15).
  kCamera,
};

/// Which peers' positions an agent asks for (exchange.positions, docs/algorithm.md "Which
/// positions an agent needs").
enum class PositionExchange {
  kAdaptiveRadius,  ///< Cortes et al.: every generator within 2 max |p_i - v| (a box around it)
  kFlower,          ///< only generators inside the balls through p_i centred at V_i's vertices
};

/// How the position reader's filter follows the flower rule's request (exchange.filter).
enum class ExchangeFilter {
  kBox,    ///< the request's bounding box, grown (few parameter updates)
  kBalls,  ///< the request's balls, grown: less traffic, more parameter updates
};

/// The config's spelling of each choice (docs/config.md).
inline const char* to_string(LawVariant v) {
  switch (v) {
    case LawVariant::kPaperLiteral:
      return "paper-literal";
    case LawVariant::kPaperNormalised:
      return "paper-normalised";
    case LawVariant::kComplete:
      return "complete";
    case LawVariant::kGreedy:
      return "greedy";
    case LawVariant::kCentralisedTour:
      return "centralised-tour";
  }
  return "unknown";
}

inline const char* to_string(InspectionRule r) {
  switch (r) {
    case InspectionRule::kPaperHalfSquare:
      return "paper-half-square";
    case InspectionRule::kRadius:
      return "radius";
    case InspectionRule::kCamera:
      return "camera";
  }
  return "unknown";
}

inline const char* to_string(PositionExchange e) {
  switch (e) {
    case PositionExchange::kAdaptiveRadius:
      return "adaptive-radius";
    case PositionExchange::kFlower:
      return "flower";
  }
  return "unknown";
}

inline const char* to_string(ExchangeFilter f) {
  switch (f) {
    case ExchangeFilter::kBox:
      return "box";
    case ExchangeFilter::kBalls:
      return "balls";
  }
  return "unknown";
}

}  // namespace uavinspect
