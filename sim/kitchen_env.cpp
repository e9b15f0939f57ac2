#include "sim/kitchen_env.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <stdexcept>
#include <string_view>

#include "sim/kitchen_scene.h"

namespace uvd::sim {
namespace {

/// Static description of one part: its joint, handle, grasp constraint and goal.
struct PartSpec {
  const char* joint;
  const char* handle_site;
  const char* grasp_eq;
  double threshold;  // completion: value beyond this (in the direction of goal)
  double goal;       // where the expert stops
};

// Indexed by subtask_index. Kettle values are distances to the pad (m).
constexpr std::array<PartSpec, kNumSubtasks> kParts = {{
    {"microwave", "microwave_handle", "grasp_microwave", -1.0, -1.05},
    {"kettle", "kettle_handle", "grasp_kettle", 0.05, 0.0},
    {"knob_bottom", "knob_bottom_handle", "grasp_knob_bottom", 1.1, 1.15},
    {"knob_top", "knob_top_handle", "grasp_knob_top", 1.1, 1.15},
    {"light_switch", "light_switch_handle", "grasp_light_switch", 0.8, 0.85},
    {"slide_cabinet", "slide_cabinet_handle", "grasp_slide_cabinet", 0.2, 0.21},
    {"hinge_cabinet", "hinge_cabinet_handle", "grasp_hinge_cabinet", 1.0, 1.05},
}};

// The gantry's Cartesian slides (x, y, z), their position actuators and the gripper fingers.
constexpr std::array<const char*, 3> kRobotSlides = {"robot_x", "robot_y", "robot_z"};
constexpr std::array<const char*, 3> kRobotActuators = {"act_x", "act_y", "act_z"};
constexpr std::array<const char*, 2> kFingerJoints = {"finger_l", "finger_r"};
constexpr std::array<const char*, 2> kFingerActuators = {"act_finger_l", "act_finger_r"};

// Bodies whose base position is jittered at reset.
constexpr std::array<const char*, 4> kJitteredBodies = {"microwave_body", "stove",
                                                        "slide_cabinet_body", "hinge_cabinet_body"};

// End-effector workspace (world frame).
const Eigen::Vector3d kWorkspaceLo(-0.7, -0.33, 0.02);
const Eigen::Vector3d kWorkspaceHi(0.7, 0.52, 0.88);
// Centre of the initial end-effector box.
const Eigen::Vector3d kHome(0.0, -0.16, 0.45);
// The integrated target never leads the end-effector by more than this (m).
constexpr double kMaxLead = 0.08;
constexpr double kFingerTravel = 0.022;
constexpr double kKettleRestHeight = 0.01;

Eigen::Vector3d vec3(const mjtNum* v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

/// Number of qpos entries of a joint (a free joint: position then quaternion), from the model.
int joint_qpos_size(const mjModel* model, int joint) {
  const int end = joint + 1 < model->njnt ? model->jnt_qposadr[joint + 1] : model->nq;
  return end - model->jnt_qposadr[joint];
}

struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

/// A named run of entries of a flat vector, e.g. the end-effector position (ee_x, ee_y, ee_z).
struct Field {
  std::string name;
  std::vector<std::string> entries;
};

/// The number of entries of fields laid out one after another.
Eigen::Index entry_count(const std::vector<Field>& layout) {
  Eigen::Index count = 0;
  for (const Field& field : layout) count += static_cast<Eigen::Index>(field.entries.size());
  return count;
}

/// The entry names of fields laid out one after another.
std::vector<std::string> entry_names(const std::vector<Field>& layout) {
  std::vector<std::string> names;
  for (const Field& field : layout)
    names.insert(names.end(), field.entries.begin(), field.entries.end());
  return names;
}

/// Fills a flat vector field by field in its layout's order, checking each field's name and
/// number of values, so that a vector and its entry names cannot drift apart.
class FieldWriter {
 public:
  FieldWriter(const char* what, const std::vector<Field>& layout)
      : what_(what), layout_(layout), out_(entry_count(layout)) {}

  void put(std::string_view name, const Eigen::Ref<const Eigen::VectorXd>& values) {
    if (next_ == layout_.size() || layout_[next_].name != name) {
      throw std::logic_error(std::string(what_) + ": field '" + std::string(name) +
                             "' is not the next one of the layout");
    }
    const auto size = static_cast<Eigen::Index>(layout_[next_].entries.size());
    if (values.size() != size) {
      throw std::logic_error(std::string(what_) + ": field '" + std::string(name) + "' has " +
                             std::to_string(values.size()) + " values, the layout names " +
                             std::to_string(size));
    }
    out_.segment(offset_, size) = values.cast<float>();
    offset_ += size;
    ++next_;
  }
  void put(std::string_view name, double value) { put(name, Eigen::Matrix<double, 1, 1>(value)); }

  /// The vector; throws std::logic_error if a field was left out.
  Eigen::VectorXf finish() {
    if (next_ != layout_.size()) {
      throw std::logic_error(std::string(what_) + ": field '" + layout_[next_].name +
                             "' was not written");
    }
    return std::move(out_);
  }

 private:
  const char* what_;
  const std::vector<Field>& layout_;
  Eigen::VectorXf out_;
  std::size_t next_ = 0;
  Eigen::Index offset_ = 0;
};

const std::vector<Field>& proprio_layout() {
  static const std::vector<Field> layout = {
      {"ee_position", {"ee_x", "ee_y", "ee_z"}},
      {"ee_velocity", {"ee_vx", "ee_vy", "ee_vz"}},
      {"fingers", {"finger_l", "finger_r"}},
  };
  return layout;
}

// Each articulated part's joint value (named after its joint, in subtask order), then the
// kettle's free-joint pose.
const std::vector<Field>& object_state_layout() {
  static const std::vector<Field> layout = [] {
    std::vector<Field> fields;
    for (int i = 0; i < kNumSubtasks; ++i) {
      if (kAllSubtasks[i] != Subtask::kKettle)
        fields.push_back({kParts[i].joint, {kParts[i].joint}});
    }
    fields.push_back(
        {"kettle_pose",
         {"kettle_x", "kettle_y", "kettle_z", "kettle_qw", "kettle_qx", "kettle_qy", "kettle_qz"}});
    return fields;
  }();
  return layout;
}

}  // namespace

std::array<float, Action::kSize> Action::to_array() const {
  return {static_cast<float>(displacement.x()), static_cast<float>(displacement.y()),
          static_cast<float>(displacement.z()), static_cast<float>(gripper)};
}

Action Action::from_array(const float* values) {
  static const char* names[kSize] = {"dx", "dy", "dz", "gripper"};
  for (int i = 0; i < kSize; ++i) {
    if (!std::isfinite(values[i])) {
      throw std::invalid_argument(std::string("action.") + names[i] + ": not a finite number");
    }
  }
  return Action{Eigen::Vector3d(values[0], values[1], values[2]), values[3]};
}

const std::vector<std::string>& proprio_fields() {
  static const std::vector<std::string> fields = entry_names(proprio_layout());
  return fields;
}

const std::vector<std::string>& object_state_fields() {
  static const std::vector<std::string> fields = entry_names(object_state_layout());
  return fields;
}

KitchenEnv::KitchenEnv(RandomizationParams randomization) : randomization_(randomization) {
  // Compiling the scene costs far more than copying it: a process compiles it once (N
  // environments of reinforcement learning spent a quarter of a short run here). Each
  // environment has its own copy, as reset() moves bodies in it.
  static const std::unique_ptr<mjModel, ModelDeleter> compiled(compile_kitchen_model());
  model_.reset(mj_copyModel(nullptr, compiled.get()));
  if (!model_) throw std::runtime_error("kitchen scene: cannot copy the MuJoCo model");
  data_.reset(mj_makeData(model_.get()));
  if (!data_) throw std::runtime_error("kitchen scene: cannot allocate the MuJoCo data");

  static_assert(kRobotSlides.size() == std::tuple_size_v<decltype(robot_qpos_)>);
  static_assert(kRobotActuators.size() == std::tuple_size_v<decltype(robot_act_)>);
  for (std::size_t i = 0; i < kRobotSlides.size(); ++i) {
    const int joint = id(mjOBJ_JOINT, kRobotSlides[i]);
    robot_qpos_[i] = model_->jnt_qposadr[joint];
    robot_dof_[i] = model_->jnt_dofadr[joint];
    robot_act_[i] = id(mjOBJ_ACTUATOR, kRobotActuators[i]);
  }
  static_assert(kFingerJoints.size() == std::tuple_size_v<decltype(finger_qpos_)>);
  static_assert(kFingerActuators.size() == std::tuple_size_v<decltype(finger_act_)>);
  for (std::size_t i = 0; i < kFingerJoints.size(); ++i) {
    finger_qpos_[i] = model_->jnt_qposadr[id(mjOBJ_JOINT, kFingerJoints[i])];
    finger_act_[i] = id(mjOBJ_ACTUATOR, kFingerActuators[i]);
  }
  for (int i = 0; i < kNumSubtasks; ++i) {
    part_joint_[i] = id(mjOBJ_JOINT, kParts[i].joint);
    handle_site_[i] = id(mjOBJ_SITE, kParts[i].handle_site);
    grasp_eq_[i] = id(mjOBJ_EQUALITY, kParts[i].grasp_eq);
  }
  ee_site_ = id(mjOBJ_SITE, "ee");
  kettle_target_site_ = id(mjOBJ_SITE, "kettle_target");
  kettle_body_ = id(mjOBJ_BODY, "kettle_body");
  column_body_ = id(mjOBJ_BODY, "column");
  lamp_mat_ = id(mjOBJ_MATERIAL, "lamp_bulb");
  burner_bottom_mat_ = id(mjOBJ_MATERIAL, "burner_bottom");
  burner_top_mat_ = id(mjOBJ_MATERIAL, "burner_top");
  substeps_ = static_cast<int>(std::lround(1.0 / (kControlHz * model_->opt.timestep)));
  body_pos0_.assign(model_->body_pos, model_->body_pos + 3 * model_->nbody);

  // ee position = slide joint values + a constant offset (the gantry is Cartesian).
  mj_forward(model_.get(), data_.get());
  for (std::size_t i = 0; i < robot_qpos_.size(); ++i) {
    joint_offset_[i] = data_->site_xpos[3 * ee_site_ + i] - data_->qpos[robot_qpos_[i]];
  }
  reset(0);
}

mjModel* KitchenEnv::compile_kitchen_model() {
  const std::string& xml = kitchen_xml();
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const char* file = "kitchen.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file, static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("kitchen scene: cannot create the virtual file");
  }
  const int slot = mj_findFileVFS(vfs.get(), file);
  std::memcpy(vfs->filedata[slot], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* model = mj_loadXML(file, vfs.get(), error, sizeof(error));
  if (!model) throw std::runtime_error(std::string("kitchen scene: ") + error);
  return model;
}

int KitchenEnv::id(mjtObj type, const std::string& name) const {
  const int i = mj_name2id(model_.get(), type, name.c_str());
  if (i < 0) throw std::runtime_error("kitchen scene: missing element '" + name + "'");
  return i;
}

void KitchenEnv::reset(std::uint64_t seed) {
  seed_ = seed;
  std::mt19937_64 rng(seed);
  auto uniform = [&rng](double half) {
    return std::uniform_real_distribution<double>(-half, half)(rng);
  };
  std::copy(body_pos0_.begin(), body_pos0_.end(), model_->body_pos);
  for (const char* body : kJitteredBodies) {
    const int b = id(mjOBJ_BODY, body);
    model_->body_pos[3 * b + 0] += uniform(randomization_.object_range);
    model_->body_pos[3 * b + 1] += uniform(randomization_.object_range * 0.5);
  }
  for (int i = 0; i < model_->neq; ++i) model_->eq_active[i] = 0;
  grasped_.reset();

  mj_resetData(model_.get(), data_.get());
  for (int i = 0; i < kNumSubtasks; ++i) {
    if (kAllSubtasks[i] == Subtask::kKettle) continue;
    const double sign = kParts[i].goal > 0 ? 1.0 : -1.0;
    const double open = std::abs(uniform(randomization_.joint_range));
    data_->qpos[model_->jnt_qposadr[part_joint_[i]]] = sign * open;
  }
  // The kettle's free joint starts with its position: jitter x and y.
  mjtNum* kettle_position = data_->qpos + model_->jnt_qposadr[id(mjOBJ_JOINT, "kettle")];
  kettle_position[0] += uniform(randomization_.kettle_range);
  kettle_position[1] += uniform(randomization_.kettle_range);

  const Eigen::Vector3d start = kHome + Eigen::Vector3d(uniform(randomization_.ee_range),
                                                        uniform(randomization_.ee_range * 0.5),
                                                        uniform(randomization_.ee_range));
  for (std::size_t i = 0; i < robot_qpos_.size(); ++i) {
    data_->qpos[robot_qpos_[i]] = start[i] - joint_offset_[i];
    data_->ctrl[robot_act_[i]] = data_->qpos[robot_qpos_[i]];
  }
  target_ = start;
  gripper_command_ = -1.0;
  steps_ = 0;
  completion_steps_.fill(std::nullopt);
  mj_forward(model_.get(), data_.get());
  // Let the kettle settle on the counter before the episode starts.
  for (int i = 0; i < substeps_; ++i) mj_step(model_.get(), data_.get());
  update_completion();
  update_visual_state();
}

void KitchenEnv::put_in_goal_state(Subtask subtask) {
  const int i = subtask_index(subtask);
  mjtNum* q = data_->qpos + model_->jnt_qposadr[part_joint_[i]];
  if (subtask == Subtask::kKettle) {
    const Eigen::Vector3d offset = kettle_target() - vec3(data_->xpos + 3 * kettle_body_);
    q[0] += offset.x();
    q[1] += offset.y();
  } else {
    q[0] = kParts[i].goal;
  }
  mj_forward(model_.get(), data_.get());
  for (int k = 0; k < substeps_; ++k) mj_step(model_.get(), data_.get());
  update_completion();
  update_visual_state();
}

void KitchenEnv::mirror(std::uint64_t seed, const std::vector<double>& qpos,
                        std::optional<Subtask> grasped) {
  if (static_cast<int>(qpos.size()) != model_->nq) {
    throw std::invalid_argument("qpos: " + std::to_string(qpos.size()) +
                                " values, the kitchen has " + std::to_string(model_->nq));
  }
  if (seed != seed_) reset(seed);
  std::copy(qpos.begin(), qpos.end(), data_->qpos);
  for (int i = 0; i < kNumSubtasks; ++i) model_->eq_active[grasp_eq_[i]] = 0;
  grasped_ = grasped;
  if (grasped) model_->eq_active[grasp_eq_[subtask_index(*grasped)]] = 1;
  mj_forward(model_.get(), data_.get());
  target_ = ee_position();
  update_visual_state();
}

std::vector<double> KitchenEnv::qpos() const {
  return std::vector<double>(data_->qpos, data_->qpos + model_->nq);
}

void KitchenEnv::step(const Action& action) {
  Eigen::Vector3d d = action.displacement;
  if (!d.allFinite()) throw std::invalid_argument("action.displacement: not finite");
  if (d.norm() > kMaxDisplacement) d *= kMaxDisplacement / d.norm();
  target_ = (target_ + d).cwiseMax(kWorkspaceLo).cwiseMin(kWorkspaceHi);
  const Eigen::Vector3d ee = ee_position();
  const Eigen::Vector3d lead = target_ - ee;
  if (lead.norm() > kMaxLead) target_ = ee + lead * (kMaxLead / lead.norm());

  gripper_command_ = std::clamp(action.gripper, -1.0, 1.0);
  if (gripper_command_ <= 0.0) release();
  for (std::size_t i = 0; i < robot_act_.size(); ++i) {
    data_->ctrl[robot_act_[i]] = target_[i] - joint_offset_[i];
  }
  const double finger = gripper_command_ > 0.0 ? kFingerTravel : 0.0;
  for (int act : finger_act_) data_->ctrl[act] = finger;

  // Gravity compensation of the column (the gantry's only vertical axis).
  const double weight = model_->body_subtreemass[column_body_] * -model_->opt.gravity[2];
  for (int i = 0; i < substeps_; ++i) {
    data_->qfrc_applied[robot_dof_[2]] = weight;
    mj_step(model_.get(), data_.get());
  }
  if (gripper_command_ > 0.0 && !grasped_ && gripper_closed()) try_grasp();
  ++steps_;
  update_completion();
  update_visual_state();
}

bool KitchenEnv::gripper_closed() const {
  return data_->qpos[finger_qpos_[0]] > 0.8 * kFingerTravel &&
         data_->qpos[finger_qpos_[1]] > 0.8 * kFingerTravel;
}

void KitchenEnv::try_grasp() {
  const Eigen::Vector3d ee = ee_position();
  int best = -1;
  double best_distance = kGraspRadius;
  for (int i = 0; i < kNumSubtasks; ++i) {
    const double distance = (handle_position(kAllSubtasks[i]) - ee).norm();
    if (distance < best_distance) {
      best = i;
      best_distance = distance;
    }
  }
  if (best < 0) return;
  // Rewrite the constraint so it holds the current relative pose (nothing jumps).
  const int eq = grasp_eq_[best];
  const int part_body = model_->eq_obj1id[eq];
  mjtNum* eq_data = model_->eq_data + mjNEQDATA * eq;
  const mjtNum* p1 = data_->xpos + 3 * part_body;
  const mjtNum* q1 = data_->xquat + 4 * part_body;
  const mjtNum* p2 = data_->xpos + 3 * column_body_;
  const mjtNum* q2 = data_->xquat + 4 * column_body_;
  if (model_->eq_type[eq] == mjEQ_CONNECT) {
    // data[0:3]: anchor on body1 (the handle, fixed); data[3:6]: the same point on body2.
    mjtNum world[3], local[3];
    mju_copy3(world, data_->site_xpos + 3 * handle_site_[best]);
    mju_subFrom3(world, p2);
    mju_rotVecMatT(local, world, data_->xmat + 9 * column_body_);
    mju_copy3(eq_data + 3, local);
  } else {
    // Weld: data[0:3] anchor on body2, data[3:6] relpos and data[6:10] relquat of body2 in
    // body1's frame.
    mjtNum delta[3], q1inv[4];
    mju_sub3(delta, p2, p1);
    mju_rotVecMatT(eq_data + 3, delta, data_->xmat + 9 * part_body);
    mju_negQuat(q1inv, q1);
    mju_mulQuat(eq_data + 6, q1inv, q2);
    mju_zero3(eq_data);
  }
  model_->eq_active[eq] = 1;
  grasped_ = kAllSubtasks[best];
}

void KitchenEnv::release() {
  if (!grasped_) return;
  model_->eq_active[grasp_eq_[subtask_index(*grasped_)]] = 0;
  grasped_.reset();
}

Eigen::Vector3d KitchenEnv::ee_position() const { return vec3(data_->site_xpos + 3 * ee_site_); }

Eigen::Vector3d KitchenEnv::handle_position(Subtask subtask) const {
  return vec3(data_->site_xpos + 3 * handle_site_[subtask_index(subtask)]);
}

Eigen::Vector3d KitchenEnv::handle_position_at(Subtask subtask, double value) const {
  const int i = subtask_index(subtask);
  if (subtask == Subtask::kKettle) {
    throw std::invalid_argument("handle_position_at: the kettle has no joint value");
  }
  const int joint = part_joint_[i];
  const Eigen::Vector3d handle = handle_position(subtask);
  const Eigen::Vector3d axis = vec3(data_->xaxis + 3 * joint);
  const double delta = value - part_value(subtask);
  if (model_->jnt_type[joint] == mjJNT_SLIDE) return handle + axis * delta;
  const Eigen::Vector3d anchor = vec3(data_->xanchor + 3 * joint);
  const Eigen::AngleAxisd rotation(delta, axis.normalized());
  return anchor + rotation * (handle - anchor);
}

double KitchenEnv::part_value(Subtask subtask) const {
  if (subtask == Subtask::kKettle) {
    const Eigen::Vector3d kettle = vec3(data_->xpos + 3 * kettle_body_);
    return (kettle - kettle_target()).head<2>().norm();
  }
  return data_->qpos[model_->jnt_qposadr[part_joint_[subtask_index(subtask)]]];
}

double KitchenEnv::part_goal_value(Subtask subtask) { return kParts[subtask_index(subtask)].goal; }

Eigen::Vector3d KitchenEnv::kettle_target() const {
  return vec3(data_->site_xpos + 3 * kettle_target_site_);
}

double KitchenEnv::kettle_handle_height() const {
  return model_->site_pos[3 * handle_site_[subtask_index(Subtask::kKettle)] + 2];
}

std::array<bool, kNumSubtasks> KitchenEnv::completed() const {
  std::array<bool, kNumSubtasks> done{};
  for (int i = 0; i < kNumSubtasks; ++i) {
    const Subtask subtask = kAllSubtasks[i];
    const double value = part_value(subtask);
    const PartSpec& part = kParts[i];
    if (subtask == Subtask::kKettle) {
      const double height = data_->xpos[3 * kettle_body_ + 2];
      done[i] = value < part.threshold && height < kKettleRestHeight;
    } else {
      done[i] = part.goal > 0 ? value >= part.threshold : value <= part.threshold;
    }
  }
  return done;
}

void KitchenEnv::update_completion() {
  const auto done = completed();
  for (int i = 0; i < kNumSubtasks; ++i) {
    if (done[i] && !completion_steps_[i]) completion_steps_[i] = steps_;
  }
}

void KitchenEnv::update_visual_state() {
  const auto done = completed();
  const bool lamp_on = done[subtask_index(Subtask::kLightSwitch)];
  float* lamp = model_->mat_rgba + 4 * lamp_mat_;
  const float on[3] = {1.0f, 0.92f, 0.55f}, off[3] = {0.30f, 0.30f, 0.28f};
  for (int c = 0; c < 3; ++c) lamp[c] = lamp_on ? on[c] : off[c];
  model_->mat_emission[lamp_mat_] = lamp_on ? 1.0f : 0.0f;

  // Burners glow progressively as their knob turns towards the completion threshold.
  const std::array<std::pair<Subtask, int>, 2> burners = {
      {{Subtask::kBottomBurner, burner_bottom_mat_}, {Subtask::kTopBurner, burner_top_mat_}}};
  for (const auto& [subtask, mat] : burners) {
    const double threshold = kParts[subtask_index(subtask)].threshold;
    const double glow = std::clamp((part_value(subtask) - 0.2) / (threshold - 0.2), 0.0, 1.0);
    const float cold[3] = {0.18f, 0.18f, 0.18f}, hot[3] = {1.0f, 0.30f, 0.05f};
    float* rgba = model_->mat_rgba + 4 * mat;
    for (int c = 0; c < 3; ++c) rgba[c] = static_cast<float>(cold[c] + glow * (hot[c] - cold[c]));
    model_->mat_emission[mat] = static_cast<float>(0.9 * glow);
  }
}

Eigen::VectorXf KitchenEnv::proprio() const {
  Eigen::VectorXd velocity(robot_dof_.size()), fingers(finger_qpos_.size());
  for (std::size_t i = 0; i < robot_dof_.size(); ++i) velocity[i] = data_->qvel[robot_dof_[i]];
  for (std::size_t i = 0; i < finger_qpos_.size(); ++i) fingers[i] = data_->qpos[finger_qpos_[i]];
  FieldWriter out("proprio", proprio_layout());
  out.put("ee_position", ee_position());
  out.put("ee_velocity", velocity);
  out.put("fingers", fingers);
  return out.finish();
}

Eigen::VectorXf KitchenEnv::object_state() const {
  FieldWriter out("object_state", object_state_layout());
  for (int i = 0; i < kNumSubtasks; ++i) {
    if (kAllSubtasks[i] != Subtask::kKettle) out.put(kParts[i].joint, part_value(kAllSubtasks[i]));
  }
  const int kettle = part_joint_[subtask_index(Subtask::kKettle)];
  out.put("kettle_pose",
          Eigen::Map<const Eigen::VectorXd>(data_->qpos + model_->jnt_qposadr[kettle],
                                            joint_qpos_size(model_.get(), kettle)));
  return out.finish();
}

}  // namespace uvd::sim
