// The pick-and-place expert's view of a rigid box or cylinder: its pose and size (object_view.hpp).
#include <algorithm>
#include <cmath>

#include "tasks/pick_place/object_view.hpp"
#include "vtla/tasks/pick_place.hpp"

namespace vtla::tasks::detail {

double fold_half_turn(double phi) {
  while (phi > M_PI / 2) phi -= M_PI;
  while (phi <= -M_PI / 2) phi += M_PI;
  return phi;
}

namespace {

const GripStyle kRigid = [] {
  GripStyle s;
  s.seed_mix = 0x5DEECE66Dull;
  s.speed = {0.17, 0.27};
  s.close_rate = {0.001, 0.002};
  s.offset_z = {-0.004, 0.002};
  s.contact = 0.3;
  s.miss_margin = 0.025;  // the measured opening, 25 mm past the object's width
  return s;
}();

class RigidObjectView : public ObjectView {
 public:
  explicit RigidObjectView(const PickPlaceEnv& env) : env_(env) {}
  Eigen::Vector3d position() const override { return env_.object_pose().translation(); }
  double bottom() const override { return position().z() - env_.object().size[2] / 2; }
  // The object's middle, but low enough on tall objects that the gripper's body stays above the
  // object's top, and high enough that the finger tips clear the table.
  double grasp_height() const override {
    const double h = env_.object().size[2];
    return std::max({h / 2, h - 0.028, 0.022});
  }
  double grasp_yaw() const override {
    const Eigen::Matrix3d R = env_.object_pose().linear();
    const ObjectSpec& o = env_.object();
    const Eigen::Vector3d axis = (o.shape == "box" && o.size[0] > o.size[1]) ? R.col(1) : R.col(0);
    return fold_half_turn(o.shape == "cylinder" ? 0.0 : std::atan2(axis.y(), axis.x()));
  }
  double seen_width(double) const override { return std::min(env_.object().size[0], env_.object().size[1]); }
  const GripStyle& style() const override { return kRigid; }

 private:
  const PickPlaceEnv& env_;
};

}  // namespace

std::unique_ptr<ObjectView> rigid_object_view(const PickPlaceEnv& env) { return std::make_unique<RigidObjectView>(env); }

}  // namespace vtla::tasks::detail
