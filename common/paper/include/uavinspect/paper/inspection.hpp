#pragma once
/// @file inspection.hpp Target inspection, eq. (13), and the inspection-status set B_i.
#include <cstdint>
#include <span>
#include <vector>

#include "uavinspect/base/types.hpp"
#include "uavinspect/base/variants.hpp"

namespace uavinspect {

/// B_i of Section V-B. The paper stores b_l = 1 for "still to inspect" and sets b_l = 0 on
/// inspection; this class stores the complement (bit set = inspected) so that the merge of
/// Algorithm 1 line 3 ("B_i = B_i v B_j", meant as: a target inspected by anyone is inspected)
/// is a plain bitwise OR. b_l = 1 - inspected(l).
class InspectionBits {
 public:
  InspectionBits() = default;
  explicit InspectionBits(std::size_t targets);

  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] bool inspected(std::size_t l) const { return (words_[l >> 6] >> (l & 63)) & 1U; }
  /// b_l of eq. (12): 1.0 while target l is still to inspect, 0.0 once inspected.
  [[nodiscard]] double weight(std::size_t l) const { return inspected(l) ? 0.0 : 1.0; }
  /// Marks l inspected; returns true when it was not inspected before.
  bool mark(std::size_t l);
  [[nodiscard]] std::size_t count() const;  ///< number of inspected targets
  [[nodiscard]] bool complete() const { return count() == size_; }
  [[nodiscard]] double fraction() const { return size_ ? double(count()) / double(size_) : 1.0; }
  /// Union of inspected targets (Algorithm 1 line 3). Returns how many bits were new.
  /// Precondition: same size (throws std::invalid_argument otherwise).
  std::size_t merge(const InspectionBits& other);
  [[nodiscard]] const std::vector<std::uint64_t>& words() const { return words_; }
  /// Rebuilds from 64-bit words (bit l of word l/64 = target l inspected). Throws
  /// std::invalid_argument when the word count does not match or bits beyond `targets` are set
  /// (a malformed message).
  static InspectionBits from_words(std::size_t targets, std::span<const std::uint64_t> words);
  bool operator==(const InspectionBits&) const = default;

 private:
  std::size_t size_ = 0;
  std::vector<std::uint64_t> words_;
};

/// The inspection distance: eq. (13) as written, 1/2 |qbar - p|^2 <= r, means |qbar - p| <= sqrt(2
/// r); the plain reading is |qbar - p| <= r.
double inspection_distance(InspectionRule rule, double r);

/// Smallest parameter s in [0, 1] at which a + s (b - a) is within `radius` of q, or a negative
/// value when the segment never comes that close. Used so a fast UAV cannot skip a target
/// between two control steps.
double first_contact(const Vec3& a, const Vec3& b, const Vec3& q, double radius);

struct NewInspection {
  int target = 0;
  double s = 0.0;  ///< parameter along the segment at first contact, in [0, 1]
};

/// eq. (13) checked along the segment a -> b that a UAV flew in one step: marks in `bits` every
/// projected target that the segment passes within `radius` of, and appends the new ones to
/// `out` (when non-null). Returns the number of new inspections.
std::size_t inspect_segment(std::span<const Vec3> projected, const Vec3& a, const Vec3& b,
                            double radius, InspectionBits& bits, std::vector<NewInspection>* out);

/// A facet is inspected when its three vertices and its centre are (Section VI-B).
bool facet_inspected(const std::array<int, 4>& facet, const InspectionBits& bits);

}  // namespace uavinspect
