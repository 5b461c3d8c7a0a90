#include "uavinspect/paper/inspection.hpp"

#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>

namespace uavinspect {

InspectionBits::InspectionBits(std::size_t targets)
    : size_(targets), words_((targets + 63) / 64, 0) {}

bool InspectionBits::mark(std::size_t l) {
  const std::uint64_t bit = std::uint64_t{1} << (l & 63);
  std::uint64_t& w = words_[l >> 6];
  const bool fresh = (w & bit) == 0;
  w |= bit;
  return fresh;
}

std::size_t InspectionBits::count() const {
  std::size_t n = 0;
  for (std::uint64_t w : words_) n += static_cast<std::size_t>(std::popcount(w));
  return n;
}

std::size_t InspectionBits::merge(const InspectionBits& other) {
  if (other.size_ != size_) {
    throw std::invalid_argument("InspectionBits::merge: sizes differ (" + std::to_string(size_) +
                                " vs " + std::to_string(other.size_) + ")");
  }
  std::size_t fresh = 0;
  for (std::size_t k = 0; k < words_.size(); ++k) {
    fresh += static_cast<std::size_t>(std::popcount(other.words_[k] & ~words_[k]));
    words_[k] |= other.words_[k];
  }
  return fresh;
}

InspectionBits InspectionBits::from_words(std::size_t targets,
                                          std::span<const std::uint64_t> words) {
  InspectionBits b(targets);
  if (words.size() != b.words_.size()) {
    throw std::invalid_argument("inspection bitset: expected " + std::to_string(b.words_.size()) +
                                " 64-bit words for " + std::to_string(targets) + " targets, got " +
                                std::to_string(words.size()));
  }
  for (std::size_t k = 0; k < words.size(); ++k) b.words_[k] = words[k];
  const std::size_t tail = targets & 63;
  if (tail != 0 && !b.words_.empty() && (b.words_.back() >> tail) != 0) {
    throw std::invalid_argument("inspection bitset: bits set beyond target " +
                                std::to_string(targets - 1));
  }
  return b;
}

double inspection_distance(InspectionRule rule, double r) {
  return rule == InspectionRule::kPaperHalfSquare ? std::sqrt(2.0 * r) : r;  // eq. (13)
}

double first_contact(const Vec3& a, const Vec3& b, const Vec3& q, double radius) {
  // |a + s d - q|^2 = radius^2  ->  (d.d) s^2 + 2 (d.w) s + (w.w - radius^2) = 0, w = a - q.
  const Vec3 d = b - a;
  const Vec3 w = a - q;
  const double c = w.squaredNorm() - radius * radius;
  if (c <= 0.0) return 0.0;  // already within range at the start
  const double dd = d.squaredNorm();
  if (dd == 0.0) return -1.0;
  const double bh = d.dot(w);
  if (bh >= 0.0) return -1.0;  // moving away
  const double disc = bh * bh - dd * c;
  if (disc < 0.0) return -1.0;
  const double s = (-bh - std::sqrt(disc)) / dd;
  return s <= 1.0 ? s : -1.0;
}

std::size_t inspect_segment(std::span<const Vec3> projected, const Vec3& a, const Vec3& b,
                            double radius, InspectionBits& bits, std::vector<NewInspection>* out) {
  std::size_t fresh = 0;
  for (std::size_t l = 0; l < projected.size(); ++l) {
    if (bits.inspected(l)) continue;
    const double s = first_contact(a, b, projected[l], radius);
    if (s < 0.0) continue;
    bits.mark(l);
    ++fresh;
    if (out) out->push_back({static_cast<int>(l), s});
  }
  return fresh;
}

bool facet_inspected(const std::array<int, 4>& facet, const InspectionBits& bits) {
  for (int t : facet) {
    if (!bits.inspected(static_cast<std::size_t>(t))) return false;
  }
  return true;
}

}  // namespace uavinspect
