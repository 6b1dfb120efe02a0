#include "sim/physics_world.h"

#include <BulletDynamics/Vehicle/btRaycastVehicle.h>
#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace copo::sim {
namespace {

// The wheels only ever meet the flat ground at z = 0, so their suspension rays are solved in
// closed form instead of through the broadphase (the naive world->rayTest was a large part of
// the step). btRaycastVehicle only needs a non-null result and the hit data.
class FlatGroundRaycaster : public btVehicleRaycaster {
 public:
  void* castRay(const btVector3& from, const btVector3& to,
                btVehicleRaycasterResult& result) override {
    const btScalar z0 = from.z(), z1 = to.z();
    if (z0 < btScalar(0) || z1 > btScalar(0) || z0 == z1) return nullptr;
    const btScalar f = z0 / (z0 - z1);
    result.m_hitPointInWorld = from.lerp(to, f);
    result.m_hitNormalInWorld = btVector3(0, 0, 1);
    result.m_distFraction = f;
    return this;
  }
};

struct Vehicle {
  btRigidBody* body = nullptr;
  btRaycastVehicle* raycast = nullptr;
  bool frozen = false;
  bool in_use = false;
};

}  // namespace

struct PhysicsWorld::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  FlatGroundRaycaster raycaster;
  btBoxShape box;
  btCompoundShape chassis{false, 1};
  btVector3 inertia;
  btRaycastVehicle::btVehicleTuning tuning;
  std::vector<Vehicle> vehicles;
  std::vector<std::unique_ptr<btBoxShape>> static_shapes;
  std::vector<std::unique_ptr<btRigidBody>> static_bodies;
  // The ground as a body too, not only for the wheels' rays: a vehicle placed above its rest
  // height (VehicleParams::spawn_height) lands on it and bounces, as in the reference simulator.
  btStaticPlaneShape ground_shape{btVector3(0, 0, 1), 0};
  std::unique_ptr<btRigidBody> ground;
  std::vector<int> free_handles;  // LIFO so that handle reuse is deterministic
  int live = 0;

  explicit Impl(const VehicleParams& p)
      : box(btVector3(0.5 * p.chassis_width, 0.5 * p.chassis_length, 0.5 * p.chassis_height)) {
    world.setGravity(btVector3(0, 0, -p.gravity));
    // The chassis origin is the floor of the box: the centre of mass sits low, as in the
    // reference simulator where the box shape is offset up by half its height.
    btTransform t;
    t.setIdentity();
    t.setOrigin(btVector3(0, 0, 0.5 * p.chassis_height));
    chassis.addChildShape(t, &box);
    box.calculateLocalInertia(p.mass, inertia);
    tuning.m_suspensionStiffness = p.suspension_stiffness;
    tuning.m_suspensionCompression = p.damping_compression;
    tuning.m_suspensionDamping = p.damping_relaxation;
    tuning.m_maxSuspensionTravelCm = p.suspension_travel_cm;
    tuning.m_frictionSlip = p.friction_slip;
    tuning.m_maxSuspensionForce = p.max_suspension_force;
    if (p.spawn_height >= 0) {
      btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, &ground_shape);
      info.m_friction = p.ground_friction;
      ground = std::make_unique<btRigidBody>(info);
      ground->setUserIndex(kGroundIndex);
      world.addRigidBody(ground.get());
    }
  }
  static constexpr int kGroundIndex = std::numeric_limits<int>::min();
  ~Impl() {
    for (Vehicle& v : vehicles) release(v);
    for (auto& b : static_bodies) world.removeRigidBody(b.get());
    if (ground) world.removeRigidBody(ground.get());
  }
  void release(Vehicle& v) {
    if (!v.in_use) return;
    if (v.raycast) {
      world.removeAction(v.raycast);
      delete v.raycast;
    }
    world.removeRigidBody(v.body);
    delete v.body;
    v = Vehicle{};
  }
  Vehicle& at(int h) {
    if (h < 0 || h >= static_cast<int>(vehicles.size()) || !vehicles[h].in_use)
      throw std::out_of_range("PhysicsWorld: no vehicle with handle " + std::to_string(h));
    return vehicles[h];
  }
};

PhysicsWorld::PhysicsWorld(const VehicleParams& params)
    : impl_(std::make_unique<Impl>(params)), params_(params) {
  contacts_.reserve(64);
}

PhysicsWorld::~PhysicsWorld() = default;

int PhysicsWorld::add_vehicle(double x, double y, double heading, double speed) {
  const VehicleParams& p = params_;
  Impl& m = *impl_;
  int h;
  if (!m.free_handles.empty()) {
    h = m.free_handles.back();
    m.free_handles.pop_back();
  } else {
    h = static_cast<int>(m.vehicles.size());
    m.vehicles.emplace_back();
  }
  // Rest height: each wheel carries a quarter of the weight, stiffness is per unit mass.
  const double compression = p.gravity / (4.0 * p.suspension_stiffness);
  const double z = p.spawn_height >= 0
                       ? p.spawn_height
                       : p.suspension_rest - compression + p.wheel_radius - p.wheel_height;
  btTransform t;
  t.setIdentity();
  t.setOrigin(btVector3(x, y, z));
  // Chassis forward is local +y: rotate so that it points along `heading`.
  t.setRotation(btQuaternion(btVector3(0, 0, 1), heading - 0.5 * SIMD_PI));
  Vehicle& v = m.vehicles[h];
  // No motion state: nothing reads interpolated transforms, and syncing them costs time.
  btRigidBody::btRigidBodyConstructionInfo info(p.mass, nullptr, &m.chassis, m.inertia);
  info.m_startWorldTransform = t;
  info.m_friction = p.ground_friction;
  v.body = new btRigidBody(info);
  v.body->setActivationState(DISABLE_DEACTIVATION);
  v.body->setUserIndex(h);
  v.body->setLinearVelocity(btVector3(std::cos(heading), std::sin(heading), 0) * speed);
  m.world.addRigidBody(v.body);
  v.raycast = new btRaycastVehicle(m.tuning, v.body, &m.raycaster);
  v.raycast->setCoordinateSystem(0, 2, 1);  // right = x, up = z, forward = y
  // With z up, forward = ground normal x axle, so the axle points to +x for a +y forward.
  const btVector3 down(0, 0, -1), axle(1, 0, 0);
  const double cx = p.wheel_lateral, cz = p.wheel_height;
  const btVector3 points[4] = {{btScalar(-cx), btScalar(p.wheel_front), btScalar(cz)},
                               {btScalar(cx), btScalar(p.wheel_front), btScalar(cz)},
                               {btScalar(-cx), btScalar(-p.wheel_rear), btScalar(cz)},
                               {btScalar(cx), btScalar(-p.wheel_rear), btScalar(cz)}};
  for (int i = 0; i < 4; ++i) {
    btWheelInfo& wheel = v.raycast->addWheel(points[i], down, axle, p.suspension_rest,
                                             p.wheel_radius, m.tuning, i < 2);
    wheel.m_rollInfluence = p.roll_influence;
    wheel.m_wheelsDampingRelaxation = p.damping_relaxation;
    wheel.m_wheelsDampingCompression = p.damping_compression;
  }
  v.raycast->resetSuspension();
  for (int i = 0; i < 4; ++i) v.raycast->updateWheelTransform(i, true);
  m.world.addAction(v.raycast);
  v.in_use = true;
  ++m.live;
  return h;
}

void PhysicsWorld::remove_vehicle(int handle) {
  Impl& m = *impl_;
  m.release(m.at(handle));
  m.free_handles.push_back(handle);
  --m.live;
}

void PhysicsWorld::freeze_vehicle(int handle) {
  Impl& m = *impl_;
  Vehicle& v = m.at(handle);
  if (v.frozen) return;
  m.world.removeAction(v.raycast);
  delete v.raycast;
  v.raycast = nullptr;
  m.world.removeRigidBody(v.body);
  v.body->setLinearVelocity(btVector3(0, 0, 0));
  v.body->setAngularVelocity(btVector3(0, 0, 0));
  v.body->setMassProps(0, btVector3(0, 0, 0));
  v.body->setCollisionFlags(v.body->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
  v.body->updateInertiaTensor();
  m.world.addRigidBody(v.body);
  v.frozen = true;
}

bool PhysicsWorld::is_frozen(int handle) const { return impl_->at(handle).frozen; }

void PhysicsWorld::add_static_box(double x, double y, double heading, double length, double width,
                                  double height) {
  Impl& m = *impl_;
  auto shape = std::make_unique<btBoxShape>(btVector3(0.5 * length, 0.5 * width, 0.5 * height));
  btTransform t;
  t.setIdentity();
  t.setOrigin(btVector3(x, y, 0.5 * height));
  t.setRotation(btQuaternion(btVector3(0, 0, 1), heading));
  btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, shape.get());
  info.m_startWorldTransform = t;
  auto body = std::make_unique<btRigidBody>(info);
  body->setUserIndex(-1 - static_cast<int>(m.static_bodies.size()));
  m.world.addRigidBody(body.get());
  m.static_shapes.push_back(std::move(shape));
  m.static_bodies.push_back(std::move(body));
}

void PhysicsWorld::set_control(int handle, const VehicleControl& c) {
  Vehicle& v = impl_->at(handle);
  if (!v.raycast) return;
  for (int i = 0; i < 2; ++i) v.raycast->setSteeringValue(c.steering_rad, i);
  for (int i = 0; i < 4; ++i) {
    v.raycast->applyEngineForce(c.engine_force, i);
    v.raycast->setBrake(c.brake, i);
  }
}

void PhysicsWorld::substep(double dt) {
  Impl& m = *impl_;
  // maxSubSteps = 0: exactly one internal step of dt, no accumulator drift.
  m.world.stepSimulation(dt, 0, dt);
  contacts_.clear();
  const int n = m.dispatcher.getNumManifolds();
  for (int i = 0; i < n; ++i) {
    const btPersistentManifold* mf = m.dispatcher.getManifoldByIndexInternal(i);
    // Touching the ground is no crash.
    if (mf->getBody0()->getUserIndex() == Impl::kGroundIndex ||
        mf->getBody1()->getUserIndex() == Impl::kGroundIndex)
      continue;
    bool touching = false;
    for (int c = 0; c < mf->getNumContacts() && !touching; ++c)
      touching = mf->getContactPoint(c).getDistance() <= btScalar(0);
    if (touching)
      contacts_.emplace_back(mf->getBody0()->getUserIndex(), mf->getBody1()->getUserIndex());
  }
}

VehicleState PhysicsWorld::state(int handle) const {
  const Vehicle& v = impl_->at(handle);
  const btTransform& t = v.body->getWorldTransform();
  const btMatrix3x3& b = t.getBasis();
  VehicleState s;
  s.x = t.getOrigin().x();
  s.y = t.getOrigin().y();
  s.z = t.getOrigin().z();
  const btVector3 fwd = b.getColumn(1);
  s.heading = std::atan2(fwd.y(), fwd.x());
  s.roll_pitch_cos = b.getColumn(2).z();
  const btVector3& lv = v.body->getLinearVelocity();
  s.vx = lv.x();
  s.vy = lv.y();
  s.speed = std::hypot(s.vx, s.vy);
  s.steering = v.raycast ? v.raycast->getSteeringValue(0) : 0.0;
  return s;
}

int PhysicsWorld::num_vehicles() const { return impl_->live; }

}  // namespace copo::sim
