#ifdef OCP_HAVE_MUJOCO
#include "problems/mujoco_smooth_contact.h"

#include <cmath>
#include <mutex>
#include <stdexcept>
#include <unordered_map>
#include <vector>

namespace ocp::tasks::mujoco {
namespace {

// A ground-contact point: a capsule end or a sphere centre, in its geom's frame.
struct ContactPoint {
  int geom;
  double offset;  // along the geom's z axis (± the capsule's half length; 0 for a sphere)
  double radius;
};

struct SmoothModel {
  SmoothContactParameters parameters;
  std::vector<ContactPoint> points;
  std::vector<int> limited_joints;  // hinge or slide joints with limits
};

double Softplus(double z) { return z > 30.0 ? z : std::log1p(std::exp(z)); }
double Sigmoid(double z) { return z >= 0.0 ? 1.0 / (1.0 + std::exp(-z)) : std::exp(z) / (1.0 + std::exp(z)); }

struct Registry {
  std::mutex mutex;
  std::unordered_map<const mjModel*, SmoothModel> models;
  mjfGeneric previous = nullptr;  // a passive callback installed before ours
};
Registry& TheRegistry() {
  static Registry registry;
  return registry;
}

void AddGroundForces(const mjModel* m, mjData* d, const SmoothModel& s) {
  const SmoothContactParameters& p = s.parameters;
  const int nv = m->nv;
  mjtNum jacp[3 * 64];  // 3 × nv, nv ≤ 64 (checked at registration)
  for (const ContactPoint& c : s.points) {
    const mjtNum* x = d->geom_xpos + 3 * c.geom;
    const mjtNum* R = d->geom_xmat + 9 * c.geom;
    // the geom's z axis is R's third column
    const mjtNum point[3] = {x[0] + c.offset * R[2], x[1] + c.offset * R[5], x[2] + c.offset * R[8]};
    const double z = -(point[2] - c.radius) / p.width;
    if (z < -40.0) continue;  // > 40 σ above the ground: the force is below e^-40 of k σ
    mj_jac(m, d, jacp, nullptr, point, m->geom_bodyid[c.geom]);
    double v[3] = {0.0, 0.0, 0.0};
    for (int r = 0; r < 3; ++r)
      for (int j = 0; j < nv; ++j) v[r] += jacp[r * nv + j] * d->qvel[j];
    const double spring = p.stiffness * p.width * Softplus(z);
    const double normal = spring - p.damping * v[2] * Sigmoid(z);
    const double slip = std::sqrt(v[0] * v[0] + v[1] * v[1] + p.slip_velocity * p.slip_velocity);
    const double f[3] = {-p.friction * spring * v[0] / slip, -p.friction * spring * v[1] / slip, normal};
    for (int j = 0; j < nv; ++j) d->qfrc_passive[j] += jacp[j] * f[0] + jacp[nv + j] * f[1] + jacp[2 * nv + j] * f[2];
  }
}

void AddLimitForces(const mjModel* m, mjData* d, const SmoothModel& s) {
  const SmoothContactParameters& p = s.parameters;
  for (const int j : s.limited_joints) {
    const double q = d->qpos[m->jnt_qposadr[j]], qdot = d->qvel[m->jnt_dofadr[j]];
    const double lo = m->jnt_range[2 * j], hi = m->jnt_range[2 * j + 1];
    const double below = (lo - q) / p.limit_width, above = (q - hi) / p.limit_width;
    d->qfrc_passive[m->jnt_dofadr[j]] += p.limit_stiffness * p.limit_width * (Softplus(below) - Softplus(above)) -
                                         p.limit_damping * qdot * (Sigmoid(below) + Sigmoid(above));
  }
}

void SmoothPassive(const mjModel* m, mjData* d) {
  Registry& registry = TheRegistry();
  if (registry.previous) registry.previous(m, d);
  const SmoothModel* s = nullptr;
  {
    const std::lock_guard<std::mutex> lock(registry.mutex);
    const auto it = registry.models.find(m);
    if (it != registry.models.end()) s = &it->second;  // stable: erased only by m's owner
  }
  if (!s) return;
  AddGroundForces(m, d, *s);
  AddLimitForces(m, d, *s);
}

}  // namespace

SmoothContactRegistration::SmoothContactRegistration(mjModel* m, const SmoothContactParameters& parameters) : model_(m) {
  if (m->nv > 64) throw std::runtime_error("smooth contacts: models with nv > 64 are not supported");
  m->opt.disableflags |= mjDSBL_CONTACT | mjDSBL_LIMIT;
  SmoothModel s;
  s.parameters = parameters;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] == 0) continue;  // the world's geoms (the floor)
    if (m->geom_type[g] == mjGEOM_SPHERE) s.points.push_back({g, 0.0, m->geom_size[3 * g]});
    if (m->geom_type[g] == mjGEOM_CAPSULE) {
      s.points.push_back({g, m->geom_size[3 * g + 1], m->geom_size[3 * g]});
      s.points.push_back({g, -m->geom_size[3 * g + 1], m->geom_size[3 * g]});
    }
  }
  for (int j = 0; j < m->njnt; ++j)
    if (m->jnt_limited[j] && (m->jnt_type[j] == mjJNT_HINGE || m->jnt_type[j] == mjJNT_SLIDE)) s.limited_joints.push_back(j);
  Registry& registry = TheRegistry();
  const std::lock_guard<std::mutex> lock(registry.mutex);
  if (mjcb_passive != SmoothPassive) {
    registry.previous = mjcb_passive;
    mjcb_passive = SmoothPassive;
  }
  registry.models[m] = std::move(s);
}

SmoothContactRegistration::~SmoothContactRegistration() {
  Registry& registry = TheRegistry();
  const std::lock_guard<std::mutex> lock(registry.mutex);
  registry.models.erase(model_);
}

}  // namespace ocp::tasks::mujoco
#endif
