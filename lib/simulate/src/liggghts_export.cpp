#include "fingering/simulate/liggghts_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "fingering/core/atomic_file.hpp"
#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/dem/insertion.hpp"
#include "fingering/simulate/initial.hpp"
#include "fingering/simulate/setup.hpp"

namespace fingering::simulate {
namespace fs = std::filesystem;
using dem::ContainerGeometry;
using dem::ParticleState;
namespace {

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

struct Quad {
  std::string name;
  double p[4][3];
  double normal[3];
};

std::string stl(const Quad& q) {
  std::ostringstream s;
  s << "solid " << q.name << "\n";
  const int tri[2][3] = {{0, 1, 2}, {0, 2, 3}};
  for (const auto& t : tri) {
    s << "facet normal " << num(q.normal[0]) << " " << num(q.normal[1]) << " " << num(q.normal[2])
      << "\n  outer loop\n";
    for (int v : t)
      s << "    vertex " << num(q.p[v][0]) << " " << num(q.p[v][1]) << " " << num(q.p[v][2])
        << "\n";
    s << "  endloop\nendfacet\n";
  }
  s << "endsolid " << q.name << "\n";
  return s.str();
}

std::string matrix3(double pp, double pw) {
  // types 1, 2: particles; 3: walls
  return "3 " + num(pp) + " " + num(pp) + " " + num(pw) + " " + num(pp) + " " + num(pp) + " " +
         num(pw) + " " + num(pw) + " " + num(pw) + " " + num(pw);
}

// Height of a layer's insert/pack region: three layer heights, or more where the region's
// cross-section (the container less a radius margin on each side) would hold the layer's
// particles at a poured solid fraction above 0.15; insert/pack places fewer particles than asked
// in a crowded region (../shared/docs/liggghts-notes.md).
double insertion_height(const Config& c, const SpeciesConfig& s) {
  const double rm = 0.5 * s.diameter_m * (1 + s.size_spread);
  ContainerGeometry g;
  g.width = c.container.width;
  g.depth = c.container.depth;
  const std::size_t n = dem::layer_count(layer_spec(c, s, 0), g);
  const double r = 0.5 * s.diameter_m;
  const double v = 4.0 / 3.0 * std::numbers::pi * r * r * r * (1.0 + s.size_spread * s.size_spread);
  const double area =
      std::max(c.container.width - 2 * rm, rm) * std::max(c.container.depth - 2 * rm, rm);
  return std::max(3.0 * s.layer_height_m, static_cast<double>(n) * v / (0.15 * area));
}

/// The container's walls as mesh planes, slightly larger than the container so corners stay
/// closed; the side walls reach from below the lowest bottom to `ztop` - `m`.
std::vector<Quad> container_walls(const Config& c, double ztop, double m) {
  const double x0 = c.container.x0, y0 = c.container.y0, z0 = c.container.z0;
  const double W = c.container.width, D = c.container.depth, H = c.container.height;
  const double A = c.container.amplitude;
  std::vector<Quad> walls;
  const double zl = z0 - A - m, zh = ztop - m;
  walls.push_back({"wall_bottom",
                   {{x0 - m, y0 - m, z0},
                    {x0 + W + m, y0 - m, z0},
                    {x0 + W + m, y0 + D + m, z0},
                    {x0 - m, y0 + D + m, z0}},
                   {0, 0, 1}});
  if (c.container.lid)
    walls.push_back({"wall_lid",
                     {{x0 - m, y0 - m, z0 + H},
                      {x0 + W + m, y0 - m, z0 + H},
                      {x0 + W + m, y0 + D + m, z0 + H},
                      {x0 - m, y0 + D + m, z0 + H}},
                     {0, 0, -1}});
  if (!c.container.periodic_x) {
    walls.push_back(
        {"wall_x_lo",
         {{x0, y0 - m, zl}, {x0, y0 + D + m, zl}, {x0, y0 + D + m, zh}, {x0, y0 - m, zh}},
         {1, 0, 0}});
    walls.push_back({"wall_x_hi",
                     {{x0 + W, y0 - m, zl},
                      {x0 + W, y0 + D + m, zl},
                      {x0 + W, y0 + D + m, zh},
                      {x0 + W, y0 - m, zh}},
                     {-1, 0, 0}});
  }
  walls.push_back({"wall_y_lo",
                   {{x0 - m, y0, zl}, {x0 + W + m, y0, zl}, {x0 + W + m, y0, zh}, {x0 - m, y0, zh}},
                   {0, 1, 0}});
  walls.push_back({"wall_y_hi",
                   {{x0 - m, y0 + D, zl},
                    {x0 + W + m, y0 + D, zl},
                    {x0 + W + m, y0 + D, zh},
                    {x0 - m, y0 + D, zh}},
                   {0, -1, 0}});
  return walls;
}

/// The LIGGGHTS data file of the initial particles (box [bx0, bx1] x the container's y and z).
std::string data_file(
    const Config& c, const ParticleState& p, double bx0, double bx1, double ztop, double m) {
  const double y0 = c.container.y0, z0 = c.container.z0;
  const double D = c.container.depth, A = c.container.amplitude;
  const ParticleState* parts = &p;
  std::ostringstream data;
  data << "fingering simulate --export-liggghts: initial particles\n\n"
       << parts->size() << " atoms\n3 atom types\n\n"
       << num(bx0) << " " << num(bx1) << " xlo xhi\n"
       << num(y0 - m) << " " << num(y0 + D + m) << " ylo yhi\n"
       << num(z0 - A - m) << " " << num(ztop) << " zlo zhi\n\nAtoms\n\n";
  for (std::size_t i = 0; i < parts->size(); ++i) {
    const double r = parts->radius[i];
    const double rho = parts->mass[i] / (4.0 / 3.0 * std::numbers::pi * r * r * r);
    const int type = parts->species[i] == 0 ? c.light.type : c.heavy.type;
    data << parts->id[i] << " " << type << " " << num(2 * r) << " " << num(rho) << " "
         << num(parts->x[i]) << " " << num(parts->y[i]) << " " << num(parts->z[i]) << "\n";
  }
  data << "\nVelocities\n\n";
  for (std::size_t i = 0; i < parts->size(); ++i)
    data << parts->id[i] << " " << num(parts->vx[i]) << " " << num(parts->vy[i]) << " "
         << num(parts->vz[i]) << " " << num(parts->wx[i]) << " " << num(parts->wy[i]) << " "
         << num(parts->wz[i]) << "\n";
  return data.str();
}

/// The pours of the layers (insert/pack per species, then `settle` steps each).
void write_pours(std::ostream& in, const Config& c, long long settle) {
  const double x0 = c.container.x0, y0 = c.container.y0, z0 = c.container.z0;
  const double W = c.container.width, D = c.container.depth;
  const SpeciesConfig* layers[2] = {&c.light, &c.heavy};
  double zstart = z0;
  long long seed = 10007 + 2 * (c.run.seed % 100000);
  auto next_seed = [&] {
    // LIGGGHTS wants primes above 10000 for its seeds.
    for (seed += 1;; ++seed) {
      bool prime = seed > 10000;
      for (long long d = 2; prime && d * d <= seed; ++d) prime = seed % d != 0;
      if (prime) return seed;
    }
  };
  for (int sp = 0; sp < 2; ++sp) {
    const SpeciesConfig& s = *layers[sp];
    if (s.layer_height_m <= 0) continue;
    const std::string tag = sp == 0 ? "L" : "H";
    ContainerGeometry g;
    g.width = W;
    g.depth = D;
    const std::size_t n = dem::layer_count(layer_spec(c, s, 0), g);
    const double r = 0.5 * s.diameter_m;
    const double radii[3] = {r * (1 - s.size_spread), r, r * (1 + s.size_spread)};
    for (int k = 0; k < 3; ++k)
      in << "fix             pt" << tag << k << " all particletemplate/sphere " << next_seed()
         << " atom_type " << s.type << " density constant " << num(s.density_kg_per_m3)
         << " radius constant " << num(radii[k]) << "\n";
    in << "fix             pd" << tag << " all particledistribution/discrete/numberbased "
       << next_seed() << " 3 pt" << tag << "0 0.25 pt" << tag << "1 0.5 pt" << tag << "2 0.25\n";
    const double rm = radii[2];
    const double z_lo = zstart + (sp == 0 ? 0.0 : 0.1 * s.layer_height_m);
    in << "region          ins" << tag << " block " << num(x0 + rm) << " " << num(x0 + W - rm)
       << " " << num(y0 + rm) << " " << num(y0 + D - rm) << " " << num(z_lo + rm) << " "
       << num(z_lo + insertion_height(c, s)) << " units box\n"
       << "fix             ins" << tag << " all insert/pack seed " << next_seed()
       << " distributiontemplate pd" << tag
       << " maxattempt 500 insert_every once overlapcheck yes all_in yes vel constant 0. 0. 0. "
          "region ins"
       << tag << " particles_in_region " << n << "\n"
       << "run             " << settle << "\nunfix           ins" << tag << "\n\n";
    zstart += s.layer_height_m;
  }
}

/// What the export cannot write, refused before anything is read or written.
void check_exportable(const Config& c, const std::string& what, bool has_initial) {
  if (!((c.light.type == 1 && c.heavy.type == 2) || (c.light.type == 2 && c.heavy.type == 1)))
    throw InputError(what + ": light.type and heavy.type must be 1 and 2 (the walls are type 3)");
  if (c.container.ramp > 0)
    throw InputError(what + ": vibration.ramp_s = " + number_text(c.container.ramp) +
                     " has no LIGGGHTS equivalent (move/mesh wiggle starts at full amplitude); "
                     "export with vibration.ramp_s = 0");
  if (!has_initial && c.insertion.friction >= 0.0)
    throw InputError(what + ": insertion.friction = " + number_text(c.insertion.friction) +
                     " is not exported (the deck pours with the run's friction); export the "
                     "settled bed instead (a run's particles.h5 as the initial state)");
}

/// The deck's opening lines: what it is, the gas left out, the atom style and units.
void write_header(std::ostream& in, const Config& c) {
  in << "# LIGGGHTS-PUBLIC 3.8 deck exported by `fingering simulate --export-liggghts` (preset "
     << c.preset << ")\n"
     << "# Run: liggghts -in in.fingering -screen /dev/null   (or: mpirun -np P liggghts -in "
        "in.fingering ...)\n"
     << "# Same contact model, walls, vibration and time step as the toolkit's engine "
        "(docs/generator.md).\n\n"
     << (c.gas.enabled
             ? "# The gas (gas.enabled = true in the config) is NOT exported: LIGGGHTS alone "
               "has no gas phase (CFDEM couples one); this deck is the DEM only.\n\n"
             : "")
     << "atom_style      granular\natom_modify     map array\n"
     << (std::max(c.contact.youngs_modulus_pa, c.wall.youngs_modulus_pa) > 1e9
             ? "hard_particles  yes  # a Young's modulus above LIGGGHTS' 1e9 Pa guard\n"
             : "")
     << "boundary        " << (c.container.periodic_x ? "p" : "f") << " f f\n"
     << "newton          off\ncommunicate     single vel yes\nunits           si\n\n";
}

/// Neighbour list, materials, the contact model (pair and walls), integrator, gravity, computes.
void write_contacts(std::ostream& in, const Config& c, double dt, const std::vector<Quad>& walls) {
  const bool rolling = c.contact.rolling_friction > 0 || c.wall.rolling_friction > 0;
  const std::string model =
      std::string("model hertz tangential history") + (rolling ? " rolling_friction cdt" : "");
  // A model keyword follows every model_type/model_name pair (gran_model_hertz); in the wall fix
  // after its mesh list (LIGGGHTS 3.8 refuses it before `mesh`).
  const std::string limit = c.contact.limit_force ? " limitForce on" : "";
  in << "neighbor        " << num(c.engine.skin_m) << " bin\nneigh_modify    delay 0\n\n"
     << "# Materials: types 1, 2 particles, type 3 the walls\n"
     << "fix             m1 all property/global youngsModulus peratomtype "
     << num(c.contact.youngs_modulus_pa) << " " << num(c.contact.youngs_modulus_pa) << " "
     << num(c.wall.youngs_modulus_pa) << "\n"
     << "fix             m2 all property/global poissonsRatio peratomtype "
     << num(c.contact.poisson_ratio) << " " << num(c.contact.poisson_ratio) << " "
     << num(c.wall.poisson_ratio) << "\n"
     << "fix             m3 all property/global coefficientRestitution peratomtypepair "
     << matrix3(c.contact.restitution, c.wall.restitution) << "\n"
     << "fix             m4 all property/global coefficientFriction peratomtypepair "
     << matrix3(c.contact.friction, c.wall.friction) << "\n";
  if (rolling)
    in << "fix             m5 all property/global coefficientRollingFriction peratomtypepair "
       << matrix3(c.contact.rolling_friction, c.wall.rolling_friction) << "\n";
  in << "\npair_style      gran " << model << limit << "\npair_coeff      * *\ntimestep        "
     << num(dt) << "\n\n";
  std::string names;
  for (const Quad& q : walls) {
    in << "fix             " << q.name << " all mesh/surface/planar file " << q.name
       << ".stl type 3\n";
    names += " " + q.name;
  }
  in << "fix             walls all wall/gran " << model << " mesh n_meshes " << walls.size()
     << " meshes" << names << limit << "\n"
     << "fix             integr all nve/sphere\n"
     << "fix             grav all gravity " << num(c.engine.gravity_m_per_s2)
     << " vector 0.0 0.0 -1.0\n\n"
     << "compute         cpp all pair/gran/local pos id force\ncompute         cwd all "
        "wall/gran/local\n"
     << "compute         rke all erotate/sphere\nthermo_style    custom step atoms ke c_rke "
        "cpu\nthermo          1000\n"
     << "thermo_modify   lost ignore norm no\n\n";
}

/// The walls' vibration, the dumps `fingering dumps` reads, and the run.
void write_vibration_and_dumps(std::ostream& in,
                               const Config& c,
                               double dt,
                               const std::vector<Quad>& walls) {
  const double A = c.container.amplitude;
  const double period = c.container.frequency > 0 ? 1.0 / c.container.frequency : 1.0;
  const auto every =
      std::max<long long>(1, step_count(c.run.snapshot_interval_s, dt, "snapshot_interval_s"));
  const auto steps = static_cast<long long>(step_count(c.run.duration_s, dt, "duration_s"));
  in << "# Vibration z(t) = A sin(2 pi f t) of every wall, and the dumps `fingering dumps` "
        "reads.\n";
  if (A > 0 && c.container.frequency > 0)
    for (const Quad& q : walls)
      in << "fix             mv_" << q.name << " all move/mesh mesh " << q.name
         << " wiggle amplitude 0. 0. " << num(A) << " period " << num(period) << "\n";
  in << "dump            dpart all custom " << every
     << " dump.*.txt id type x y z vx vy vz fx fy fz radius mass omegax omegay omegaz\n"
     << "dump            dpair all local " << every << " pair.*.local";
  for (int k = 1; k <= 12; ++k) in << " c_cpp[" << k << "]";
  in << "\ndump            dwall all local " << every << " wall.*.local";
  for (int k = 1; k <= 25; ++k) in << " c_cwd[" << k << "]";
  in << "\nrun             " << steps << "\n";
}

}  // namespace

void export_liggghts(Config c,
                     const fs::path& dir,
                     const std::optional<fs::path>& initial,
                     bool force,
                     std::int64_t initial_snapshot,
                     const std::string& what,
                     const std::string& force_name,
                     bool unstable_dt,
                     const std::string& unstable_dt_name) {
  validate(c);
  check_exportable(c, what, initial.has_value());
  std::optional<ParticleState> parts;
  if (initial) {
    InitialState read = read_initial(*initial, c, initial_snapshot);
    read.box.apply(c);
    parts = std::move(read.particles);
  }
  if (fs::exists(dir) && !force)
    throw InputError(what + " " + dir.string() + ": exists (pass " + force_name + " to overwrite)");
  if (fs::exists(dir) && !fs::is_directory(dir))
    throw InputError(what + " " + dir.string() + ": exists and is not a folder");
  // The step the run would take (dt_s = 0 was exported as 1e-5 where simulate takes the
  // automatic step; a dt above the limit went out unchecked).
  const double dt = choose_dt(c, parts ? &*parts : nullptr, unstable_dt, unstable_dt_name);
  // Overlapping --initial particles ended in LIGGGHTS' MPI_ABORT (issue 23 #10): the run's own
  // check, before anything is written.
  if (parts) (void)checked_initial_engine(c, *parts, dt, initial->string());
  std::error_code ec;
  if (dir.has_parent_path()) fs::create_directories(dir.parent_path(), ec);
  TempFolder stage(dir);
  const fs::path& out = stage.path();

  const double x0 = c.container.x0, y0 = c.container.y0, z0 = c.container.z0;
  const double W = c.container.width, D = c.container.depth, H = c.container.height;
  const double A = c.container.amplitude;
  const double pour_top = z0 + 1.1 * (c.light.layer_height_m + c.heavy.layer_height_m) +
                          insertion_height(c, c.heavy) + insertion_height(c, c.light);
  // The box must hold every given particle too: one above a lidless container would be lost.
  double parts_top = z0 + H;
  if (parts)
    for (std::size_t i = 0; i < parts->size(); ++i)
      parts_top = std::max(parts_top, parts->z[i] + parts->radius[i]);
  const double ztop = std::max(z0 + H, parts ? parts_top : pour_top) + A + 0.002;
  const double m = 1e-3;  // box margin around the walls
  const std::vector<Quad> walls = container_walls(c, ztop, m);
  for (const Quad& q : walls) write_text_atomically(out / (q.name + ".stl"), stl(q));

  std::ostringstream in;
  write_header(in, c);
  const double bx0 = c.container.periodic_x ? x0 : x0 - m,
               bx1 = c.container.periodic_x ? x0 + W : x0 + W + m;
  if (parts) {
    write_text_atomically(out / "data.particles", data_file(c, *parts, bx0, bx1, ztop, m));
    in << "read_data       data.particles\n";
  } else {
    in << "region          domain block " << num(bx0) << " " << num(bx1) << " " << num(y0 - m)
       << " " << num(y0 + D + m) << " " << num(z0 - A - m) << " " << num(ztop)
       << " units box\ncreate_box      3 domain\n";
  }
  write_contacts(in, c, dt, walls);
  const auto settle =
      static_cast<long long>(step_count(c.insertion.settle_time_s, dt, "insertion.settle_time_s"));
  if (!parts) write_pours(in, c, settle);
  write_vibration_and_dumps(in, c, dt, walls);
  write_text_atomically(out / "in.fingering", in.str());
  // Into place: an earlier deck (force) goes only now that the new one is complete.
  if (fs::exists(dir)) fs::remove_all(dir, ec);
  fs::rename(out, dir, ec);
  if (ec)
    throw InputError(what + " " + dir.string() + ": cannot move the deck into place (" +
                     ec.message() + ")");
  stage.release();
}

}  // namespace fingering::simulate
