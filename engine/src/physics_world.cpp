#include "uavsim/engine/physics_world.h"

#include <cassert>
#include <stdexcept>

#include <btBulletDynamicsCommon.h>

#include "uavsim/engine/fork_join.h"

namespace uavsim::engine {
namespace {

// User indices on collision objects tell the contact scan what a body is: a UAV its handle, the
// ground -1, tower k's mast and panels -2 - k.
constexpr int kGroundTag = -1;
constexpr int TowerTag(int tower) { return -2 - tower; }

btVector3 ToBt(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d FromBt(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

int Rank(Contact c) {
  switch (c) {
    case Contact::kGround: return 3;
    case Contact::kTower: return 2;
    case Contact::kUav: return 1;
    default: return 0;
  }
}

// Bodies per range of a parallel pass: a few microseconds of work, against a claim's cost of a
// fraction of one.
constexpr int kBodiesPerRange = 64;

/// body(begin, end) over ranges that cover [0, n), on `parallel`'s threads when there is one.
template <class Body>
void ForRanges(ForkJoin* parallel, int n, const Body& body) {
  if (parallel) {
    parallel->For(n, kBodiesPerRange, body);
  } else if (n > 0) {
    body(0, n);
  }
}

/// Bullet's sequential-impulse solver with the gyroscopic impulses of its bodies, the costly part
/// of converting them, split over a ForkJoin. Solver bodies are still numbered in order on the
/// calling thread, and the constraint iterations run there.
class ParallelSolver : public btSequentialImpulseConstraintSolver {
 public:
  explicit ParallelSolver(ForkJoin* parallel) : parallel_(parallel) {}

 protected:
  // btSequentialImpulseConstraintSolver::convertBodies with its gyroscopic impulses after the
  // numbering instead of between: each reads its own body and adds to its own solver body, which
  // the numbering of later bodies neither reads nor moves (the pool is reserved up front).
  void convertBodies(btCollisionObject** bodies, int n, const btContactSolverInfo& info) override {
    for (int i = 0; i < n; ++i) bodies[i]->setCompanionId(-1);
#if BT_THREADSAFE
    m_kinematicBodyUniqueIdToSolverBodyTable.resize(0);
#endif
    m_tmpSolverBodyPool.reserve(n + 1);
    m_tmpSolverBodyPool.resizeNoInitialize(0);  // Bullet's resize(0), without its unused fill value
    solver_ids_.resize(n);
    for (int i = 0; i < n; ++i) solver_ids_[i] = getOrInitSolverBody(*bodies[i], info.m_timeStep);
    ForRanges(parallel_, n, [&](int begin, int end) {
      for (int i = begin; i < end; ++i) {
        const btRigidBody* body = btRigidBody::upcast(bodies[i]);
        if (!body || !body->getInvMass()) continue;
        btSolverBody& solver_body = m_tmpSolverBodyPool[solver_ids_[i]];
        const int flags = body->getFlags();
        if (flags & BT_ENABLE_GYROSCOPIC_FORCE_EXPLICIT) {
          const btVector3 gyro = body->computeGyroscopicForceExplicit(info.m_maxGyroscopicForce);
          solver_body.m_externalTorqueImpulse -= gyro * body->getInvInertiaTensorWorld() * info.m_timeStep;
        }
        if (flags & BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_WORLD) {
          solver_body.m_externalTorqueImpulse += body->computeGyroscopicImpulseImplicit_World(info.m_timeStep);
        }
        if (flags & BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY) {
          solver_body.m_externalTorqueImpulse += body->computeGyroscopicImpulseImplicit_Body(info.m_timeStep);
        }
      }
    });
  }

 private:
  ForkJoin* parallel_;
  std::vector<int> solver_ids_;
};

/// Bullet's world with its two passes over the dynamic bodies one at a time (damping and the
/// predicted transform; the integration of the new transforms) split over a ForkJoin, as
/// btDiscreteDynamicsWorldMt splits them where Bullet is built thread-safe (Debian's is not), and
/// without the predictive-contact pass, which has nothing to do here. Each pass reads and writes
/// its own body only, so every body ends in the bits the serial passes give it (docs/model.md
/// section 7, "Cost at scale"). The rest of the step, the broadphase, narrowphase and solver,
/// stays on the calling thread.
class ParallelDynamicsWorld : public btDiscreteDynamicsWorld {
 public:
  ParallelDynamicsWorld(btDispatcher* dispatcher, btBroadphaseInterface* broadphase, btConstraintSolver* solver,
                        btCollisionConfiguration* config, ForkJoin* parallel)
      : btDiscreteDynamicsWorld(dispatcher, broadphase, solver, config), parallel_(parallel) {}

 protected:
  void predictUnconstraintMotion(btScalar dt) override {
    ForBodies([dt](btRigidBody** bodies, int n) {
      // btDiscreteDynamicsWorld::predictUnconstraintMotion, body by body.
      for (int i = 0; i < n; ++i) {
        btRigidBody* body = bodies[i];
        if (body->isStaticOrKinematicObject()) continue;
        body->applyDamping(dt);
        body->predictIntegratedTransform(dt, body->getInterpolationWorldTransform());
      }
    });
  }

  // Bullet's pass integrates every body's transform only to sweep those with a CCD motion
  // threshold, which PhysicsWorld sets on none, and resets hit fractions that only such sweeps
  // change: it has nothing to do but release last step's (absent) predictive manifolds.
  void createPredictiveContacts(btScalar) override { releasePredictiveContacts(); }

  // Bullet's pass goes on to speculative restitution over the predictive manifolds, of which
  // there are none.
  void integrateTransforms(btScalar dt) override {
    ForBodies([this, dt](btRigidBody** bodies, int n) {
      integrateTransformsInternal(bodies, n, dt);
    });
  }

 private:
  /// pass(bodies, n) over ranges of the dynamic bodies.
  template <class Pass>
  void ForBodies(const Pass& pass) {
    const int n = m_nonStaticRigidBodies.size();
    if (n == 0) return;
    btRigidBody** bodies = &m_nonStaticRigidBodies[0];
    ForRanges(parallel_, n, [&](int begin, int end) { pass(bodies + begin, end - begin); });
  }

  ForkJoin* parallel_;
};

}  // namespace

struct PhysicsWorld::Impl {
  explicit Impl(ForkJoin* parallel) : solver(parallel), world(&dispatcher, &broadphase, &solver, &config, parallel) {}

  double dt = 0.0;
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  ParallelSolver solver;
  ParallelDynamicsWorld world;

  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> statics;
  std::vector<std::unique_ptr<btRigidBody>> uavs;  // null once removed
  std::vector<vehicles::BodyState> last_state;     // kept for removed bodies
  std::vector<PhysicsWorld::Touch> contacts;
  std::vector<std::pair<int, int>> touching_pairs, previous_pairs;
  std::vector<std::pair<int, int>> new_collisions;

  btCollisionShape* Shape(std::unique_ptr<btCollisionShape> shape) {
    shapes.push_back(std::move(shape));
    return shapes.back().get();
  }

  void AddStatic(btCollisionShape* shape, const btVector3& centre, int tag) {
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, shape);
    info.m_startWorldTransform.setIdentity();
    info.m_startWorldTransform.setOrigin(centre);
    info.m_friction = 0.8;
    auto body = std::make_unique<btRigidBody>(info);
    body->setUserIndex(tag);
    world.addRigidBody(body.get());
    statics.push_back(std::move(body));
  }

  vehicles::BodyState Read(const btRigidBody& body) const {
    const btTransform& X_WB = body.getCenterOfMassTransform();
    const btQuaternion q = X_WB.getRotation();
    vehicles::BodyState s;
    s.p_W = FromBt(X_WB.getOrigin());
    s.v_W = FromBt(body.getLinearVelocity());
    s.q_WB = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
    s.w_B = s.q_WB.conjugate() * FromBt(body.getAngularVelocity());
    return s;
  }
};

PhysicsWorld::PhysicsWorld(double gravity_mps2, double dt_s, const world::GridMap& map,
                           const std::vector<world::TowerSpec>& towers, ForkJoin* parallel)
    : impl_(std::make_unique<Impl>(parallel)) {
  impl_->dt = dt_s;
  // The broadphase refits a body's tree leaf when its box leaves the leaf, and a refit costs a
  // tree update and two tree queries: for a fleet cruising at 20 m/s (8 cm a step) that was most
  // of Bullet's step. Leaves stretched ahead of the motion by four half-extents last a dozen
  // steps. The boxes themselves, hence which bodies touch, are unchanged (docs/model.md section
  // 7, "Cost at scale").
  constexpr double kLeafStretchHalfExtents = 4.0;
  impl_->broadphase.setVelocityPrediction(kLeafStretchHalfExtents);
  // Only moving bodies need new boxes: the ground, masts and panels never move, nor does a UAV
  // asleep on its panel. Bullet's default refreshes every box every step.
  impl_->world.setForceUpdateAllAabbs(false);
  impl_->world.setGravity(btVector3(0.0, 0.0, -gravity_mps2));
  // A finite slab rather than an infinite plane: an infinite plane's bounding box overlaps every
  // body, which would cost a narrow-phase test per UAV per step at 100 m altitude.
  const double half = 1.5 * map.size_m;  // extends a full map beyond every edge
  constexpr double kSlabHalfThicknessM = 5.0;
  btCollisionShape* ground =
      impl_->Shape(std::make_unique<btBoxShape>(btVector3(half, half, kSlabHalfThicknessM)));
  impl_->AddStatic(ground, btVector3(0.5 * map.size_m, 0.5 * map.size_m, -kSlabHalfThicknessM),
                   kGroundTag);
  for (int i = 0; i < static_cast<int>(towers.size()); ++i) {
    const world::TowerSpec& t = towers[i];
    const double w = 0.5 * t.mast_width_m;
    btCollisionShape* mast =
        impl_->Shape(std::make_unique<btBoxShape>(btVector3(w, w, 0.5 * t.height_m)));
    impl_->AddStatic(mast, btVector3(t.base_xy_m.x(), t.base_xy_m.y(), 0.5 * t.height_m), TowerTag(i));
    const double p = 0.5 * t.panel_size_m;
    const double thickness = world::TowerSpec::kPanelThicknessM;
    btCollisionShape* panel =
        impl_->Shape(std::make_unique<btBoxShape>(btVector3(p, p, 0.5 * thickness)));
    for (int k = 0; k < t.panels; ++k) {
      const Eigen::Vector3d top = t.PanelTop(k);
      impl_->AddStatic(panel, btVector3(top.x(), top.y(), top.z() - 0.5 * thickness), TowerTag(i));
    }
  }
}

PhysicsWorld::~PhysicsWorld() {
  for (auto& body : impl_->uavs) {
    if (body) impl_->world.removeRigidBody(body.get());
  }
  for (auto& body : impl_->statics) impl_->world.removeRigidBody(body.get());
}

int PhysicsWorld::AddQuadrotor(const vehicles::QuadrotorSpec& spec, const vehicles::BodyState& initial) {
  const int handle = static_cast<int>(impl_->uavs.size());
  btCollisionShape* hull = impl_->Shape(std::make_unique<btBoxShape>(ToBt(0.5 * spec.collision_box_m)));
  btRigidBody::btRigidBodyConstructionInfo info(spec.mass_kg, nullptr, hull, ToBt(spec.inertia_kgm2));
  info.m_startWorldTransform.setOrigin(ToBt(initial.p_W));
  info.m_startWorldTransform.setRotation(
      btQuaternion(initial.q_WB.x(), initial.q_WB.y(), initial.q_WB.z(), initial.q_WB.w()));
  // Air drag is modelled by the airframe; Bullet's own damping would add an unmodelled force.
  info.m_linearDamping = 0.0;
  info.m_angularDamping = 0.0;
  info.m_friction = 0.8;
  auto body = std::make_unique<btRigidBody>(info);
  body->setLinearVelocity(ToBt(initial.v_W));
  body->setAngularVelocity(ToBt(initial.q_WB * initial.w_B));
  body->setActivationState(DISABLE_DEACTIVATION);  // a hovering body must never be put to sleep
  body->setUserIndex(handle);
  impl_->world.addRigidBody(body.get());
  impl_->uavs.push_back(std::move(body));
  impl_->last_state.push_back(initial);
  impl_->contacts.push_back({});
  return handle;
}

void PhysicsWorld::RemoveBody(int body) {
  auto& b = impl_->uavs.at(body);
  if (!b) return;
  impl_->last_state[body] = impl_->Read(*b);
  impl_->world.removeRigidBody(b.get());
  b.reset();
  impl_->contacts[body] = {};
}

bool PhysicsWorld::HasBody(int body) const { return impl_->uavs.at(body) != nullptr; }

void PhysicsWorld::SetResting(int body, bool resting) {
  btRigidBody* b = impl_->uavs.at(body).get();
  if (!b) return;
  if (resting) {
    // Forced: a flying body is DISABLE_DEACTIVATION, which setActivationState will not leave.
    b->forceActivationState(WANTS_DEACTIVATION);
  } else {
    b->forceActivationState(DISABLE_DEACTIVATION);
    b->activate(true);
  }
}

void PhysicsWorld::ApplyWrench(int body, const vehicles::Wrench& wrench) {
  btRigidBody* b = impl_->uavs[body].get();
  assert(b);
  b->applyCentralForce(ToBt(wrench.force_W));
  b->applyTorque(ToBt(wrench.torque_W));
}

void PhysicsWorld::Step() {
  Impl& m = *impl_;
  // maxSubSteps = 0 makes Bullet take exactly one step of dt: no accumulator, no interpolation.
  m.world.stepSimulation(m.dt, 0, m.dt);

  std::fill(m.contacts.begin(), m.contacts.end(), Touch{});
  std::swap(m.previous_pairs, m.touching_pairs);
  m.touching_pairs.clear();
  const int manifolds = m.dispatcher.getNumManifolds();
  for (int i = 0; i < manifolds; ++i) {
    const btPersistentManifold* manifold = m.dispatcher.getManifoldByIndexInternal(i);
    bool touching = false;
    for (int c = 0; c < manifold->getNumContacts(); ++c) {
      touching = touching || manifold->getContactPoint(c).getDistance() <= 0.0;
    }
    if (!touching) continue;
    const int a = manifold->getBody0()->getUserIndex();
    const int b = manifold->getBody1()->getUserIndex();
    auto touch_of = [](int tag) {
      if (tag == kGroundTag) return Touch{Contact::kGround, -1};
      return tag < kGroundTag ? Touch{Contact::kTower, -2 - tag} : Touch{Contact::kUav, tag};
    };
    auto note = [&](int self, int other) {
      if (self < 0) return;
      const Touch t = touch_of(other);
      if (Rank(t.contact) > Rank(m.contacts[self].contact)) m.contacts[self] = t;
    };
    note(a, b);
    note(b, a);
    if (a >= 0 && b >= 0) m.touching_pairs.emplace_back(std::min(a, b), std::max(a, b));
  }
  m.new_collisions.clear();
  for (const auto& pair : m.touching_pairs) {
    if (std::find(m.previous_pairs.begin(), m.previous_pairs.end(), pair) == m.previous_pairs.end()) {
      m.new_collisions.push_back(pair);
    }
  }
}

vehicles::BodyState PhysicsWorld::State(int body) const {
  const btRigidBody* b = impl_->uavs.at(body).get();
  return b ? impl_->Read(*b) : impl_->last_state[body];
}

PhysicsWorld::Touch PhysicsWorld::LastTouch(int body) const { return impl_->contacts.at(body); }
const std::vector<std::pair<int, int>>& PhysicsWorld::NewUavCollisions() const {
  return impl_->new_collisions;
}

}  // namespace uavsim::engine
