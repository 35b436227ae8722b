// The presets of `fingering simulate` (config.hpp): values over the struct's defaults.
#include "fingering/core/error.hpp"
#include "fingering/simulate/config.hpp"

namespace fingering::simulate {

const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> names = {"small", "paper"};
  return names;
}

Config preset_config(const std::string& name, const std::string& what) {
  Config c;
  if (name == "small") {
    // A reduced coupled bed that grows fingers in minutes (docs/generator.md, "The small
    // preset"): 100 mm wide, so the wall modes k = m / (2 L) put the paper's lambda_c = 66.7 mm
    // at m = 3 and resolve m = 1..8 above the particle scale; one 5 mm gas cell deep (the paper
    // has two); layers of 15 mm (K h = 1.4 at lambda_c: the instability is not cut off by the
    // layer depth); 7184 particles, 20 x 1 x 10 cells. U = 1.45 m/s: at 1.13 m/s this bed stays
    // rigid, because the DEM packing is looser than the paper's (eps 0.42-0.43, not 0.40) and U_mf
    // at its own eps is higher (docs/generator.md, "What was tried"). dt = 2e-5 s is 0.21 Rayleigh
    // times of the smallest heavy particle and t_c / 18 of a heavy pair at 0.1 m/s: half the cost
    // of the paper's 1e-5 s. The struct defaults stay the DEM-only 40 x 6 x 60 mm bed that unit
    // tests build on.
    c.preset = "small";
    c.run.duration_s = 3.0;
    c.run.dt_s = 2e-5;
    c.run.snapshot_interval_s = 0.1;
    c.run.checkpoint_interval_s = 0.2;
    c.run.log_interval_s = 0.02;
    c.container.width = 0.1;
    c.container.depth = 0.005;
    c.container.height = 0.05;
    c.light.layer_height_m = 0.015;
    c.heavy.layer_height_m = 0.015;
    c.gas.enabled = true;
    c.gas.inlet_velocity_m_per_s = 1.45;
    return c;
  }
  if (name == "paper") {
    // Section 2B of the paper: 200 x 10 mm, two 100 mm layers, A = 1 mm, f = 10 Hz, U = 1.13
    // m/s (the gas section's default). The container (= the gas domain) is 250 mm tall: a 20 mm
    // wide copy of this bed settles to a top at 208.8 mm and stays at 206.3-210.0 mm over 1.7 s
    // of the coupled, vibrated run (docs/paper-reproduction.md, "Headroom"), so the 200 mm of
    // the paper's filling height put particles above the outlet; at 250 mm the top gas cell
    // (245-250 mm) is 35 mm above every particle. 7 s covers the paper's fit window (3-6 s) and
    // its Fig. 2 (6.4 s). Snapshots every 0.05 s (141; ~7 GB at full scale, against ~18 GB at
    // 0.02 s): 60 samples in the fit window.
    c.preset = "paper";
    c.run.duration_s = 7.0;
    c.run.snapshot_interval_s = 0.05;
    c.run.checkpoint_interval_s = 0.1;
    c.run.log_interval_s = 0.01;
    c.container.width = 0.2;
    c.container.depth = 0.01;
    c.container.height = 0.25;
    c.light.layer_height_m = 0.1;
    c.heavy.layer_height_m = 0.1;
    c.insertion.settle_time_s = 0.4;
    // Poured and settled with mu = 0.1, run with the paper's mu_p = mu_w = 0.3: the paper's bed
    // has a solid fraction of ~0.6 (its Section 4), which a pour with mu = 0.3 does not reach
    // (0.578 in the narrow copy: eps 0.42, where the gas then carries 82 % of the weight at
    // U = 1.13 m/s); with mu = 0.1 the copy settles at 0.597-0.617 and the gas carries 104 %
    // (docs/paper-reproduction.md, "The levers").
    c.insertion.friction = 0.1;
    c.gas.enabled = true;
    return c;
  }
  throw InputError(what + ": unknown preset '" + name + "' (expected small or paper)");
}

}  // namespace fingering::simulate
