// The Bullet world: the ground, the towers with their panels as static bodies, and one dynamic
// rigid body per UAV. Bullet types stay inside this module; callers see plain structs.
// Stepping is explicit: one call, one fixed step, never Bullet's hidden 1/60 s accumulator.
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "uavsim/vehicles/body_state.h"
#include "uavsim/vehicles/quadrotor.h"
#include "uavsim/world/grid_map.h"
#include "uavsim/world/tower.h"

namespace uavsim::engine {

class ForkJoin;

/// What a body touched during the last step.
enum class Contact {
  kNone,
  kGround,
  kTower,  ///< mast or panel
  kUav,
};

class PhysicsWorld {
 public:
  /// Ground slab under (and well beyond) the map, towers as static bodies. With `parallel`, which
  /// must outlive the world, Bullet's per-body passes of each step are split over its threads;
  /// the results are the same bits either way.
  PhysicsWorld(double gravity_mps2, double dt_s, const world::GridMap& map,
               const std::vector<world::TowerSpec>& towers, ForkJoin* parallel = nullptr);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  /// Adds a quadrotor body; returns its handle (0, 1, ... in order of addition).
  int AddQuadrotor(const vehicles::QuadrotorSpec& spec, const vehicles::BodyState& initial);
  /// Takes a body out of the simulation (dead or numerically blown up); its last state stays.
  void RemoveBody(int body);
  bool HasBody(int body) const;

  /// A body at rest on a panel with its motors stopped may sleep (Bullet skips it until woken);
  /// `false` wakes it and keeps it awake, as every flying body is.
  void SetResting(int body, bool resting);
  /// Applies a wrench for the next step only (Bullet clears forces after every step).
  void ApplyWrench(int body, const vehicles::Wrench& wrench);
  /// One fixed step of dt_s, then the contact report of every body is refreshed.
  void Step();

  vehicles::BodyState State(int body) const;
  /// What a body touched, and which tower or UAV it was (-1 for the ground or none).
  struct Touch {
    Contact contact = Contact::kNone;
    int id = -1;
  };
  /// The most important contact of `body` in the last step (ground over tower over UAV; the
  /// first found of one kind).
  Touch LastTouch(int body) const;
  /// UAV-UAV contact pairs (lower handle first) that began in the last step.
  const std::vector<std::pair<int, int>>& NewUavCollisions() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace uavsim::engine
