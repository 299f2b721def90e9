#pragma once

#include <vector>

namespace idmpc {

/// How an external force acts at a frame.
///  - Point:   a 3-D force, world-aligned, applied at the frame origin.
///  - Surface: a 6-D wrench (force, moment about the frame origin) in the frame's own axes.
enum class ContactType { Point, Surface };

inline int contactDim(ContactType type) { return type == ContactType::Point ? 3 : 6; }

/// An external force at a frame: the frame index and the force's type. A list of these and a
/// stacked vector f (3 or 6 entries each, in list order) give the external forces of RNEA/ABA.
struct FrameForce {
  int frame = 0;
  ContactType type = ContactType::Point;
};

inline int totalDim(const std::vector<FrameForce>& forces) {
  int n = 0;
  for (const FrameForce& c : forces) n += contactDim(c.type);
  return n;
}

}  // namespace idmpc
