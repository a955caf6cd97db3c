#include "uavsim/engine/physics_world.h"

#include <cassert>
#include <stdexcept>

#include <btBulletDynamicsCommon.h>

namespace uavsim::engine {
namespace {

// User indices on collision objects tell the contact scan what a body is.
constexpr int kGroundTag = -1;
constexpr int kTowerTag = -2;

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

}  // namespace

struct PhysicsWorld::Impl {
  double dt = 0.0;
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};

  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> statics;
  std::vector<std::unique_ptr<btRigidBody>> uavs;  // null once removed
  std::vector<vehicles::BodyState> last_state;     // kept for removed bodies
  std::vector<Contact> contacts;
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
                           const std::vector<world::TowerSpec>& towers)
    : impl_(std::make_unique<Impl>()) {
  impl_->dt = dt_s;
  impl_->world.setGravity(btVector3(0.0, 0.0, -gravity_mps2));
  // A finite slab rather than an infinite plane: an infinite plane's bounding box overlaps every
  // body, which would cost a narrow-phase test per UAV per step at 100 m altitude.
  const double half = 1.5 * map.size_m;  // extends a full map beyond every edge
  constexpr double kSlabHalfThicknessM = 5.0;
  btCollisionShape* ground =
      impl_->Shape(std::make_unique<btBoxShape>(btVector3(half, half, kSlabHalfThicknessM)));
  impl_->AddStatic(ground, btVector3(0.5 * map.size_m, 0.5 * map.size_m, -kSlabHalfThicknessM),
                   kGroundTag);
  for (const world::TowerSpec& t : towers) {
    const double w = 0.5 * t.mast_width_m;
    btCollisionShape* mast =
        impl_->Shape(std::make_unique<btBoxShape>(btVector3(w, w, 0.5 * t.height_m)));
    impl_->AddStatic(mast, btVector3(t.base_xy_m.x(), t.base_xy_m.y(), 0.5 * t.height_m), kTowerTag);
    const double p = 0.5 * t.panel_size_m;
    const double thickness = world::TowerSpec::kPanelThicknessM;
    btCollisionShape* panel =
        impl_->Shape(std::make_unique<btBoxShape>(btVector3(p, p, 0.5 * thickness)));
    for (int k = 0; k < t.panels; ++k) {
      const Eigen::Vector3d top = t.PanelTop(k);
      impl_->AddStatic(panel, btVector3(top.x(), top.y(), top.z() - 0.5 * thickness), kTowerTag);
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
  impl_->contacts.push_back(Contact::kNone);
  return handle;
}

void PhysicsWorld::RemoveBody(int body) {
  auto& b = impl_->uavs.at(body);
  if (!b) return;
  impl_->last_state[body] = impl_->Read(*b);
  impl_->world.removeRigidBody(b.get());
  b.reset();
  impl_->contacts[body] = Contact::kNone;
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

  std::fill(m.contacts.begin(), m.contacts.end(), Contact::kNone);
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
    auto kind_of = [](int tag) {
      return tag == kGroundTag ? Contact::kGround : tag == kTowerTag ? Contact::kTower : Contact::kUav;
    };
    auto note = [&](int self, int other) {
      if (self < 0) return;
      const Contact c = kind_of(other);
      if (Rank(c) > Rank(m.contacts[self])) m.contacts[self] = c;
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

Contact PhysicsWorld::LastContact(int body) const { return impl_->contacts.at(body); }
const std::vector<std::pair<int, int>>& PhysicsWorld::NewUavCollisions() const {
  return impl_->new_collisions;
}

}  // namespace uavsim::engine
