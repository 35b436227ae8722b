#include "fingering/dem/settings.hpp"

namespace fingering::dem {

EngineParams engine_params(const EngineSettings& engine,
                           const ContainerGeometry& container,
                           const ParticleContact& contact,
                           const WallContact& wall,
                           const std::vector<SpeciesType>& species,
                           double dt) {
  EngineParams p;
  p.container = container;
  const Material m = contact.material();
  p.species.clear();
  for (const SpeciesType& s : species)
    p.species.push_back(SpeciesInfo{s.type, s.density_kg_per_m3, m});
  p.wall_material = wall.material();
  p.restitution = contact.restitution;
  p.friction = contact.friction;
  p.rolling_friction = contact.rolling_friction;
  p.wall_restitution = wall.restitution;
  p.wall_friction = wall.friction;
  p.wall_rolling_friction = wall.rolling_friction;
  p.limit_force = contact.limit_force;
  p.gravity = engine.gravity_m_per_s2;
  p.dt = dt;
  p.skin = engine.skin_m;
  p.sort_interval = engine.sort_interval_steps;
  p.threads = static_cast<int>(engine.threads);
  return p;
}

}  // namespace fingering::dem
