#pragma once
/// Cue detection parameters, shared by the controller and its declaration policy
/// (services/controller/declaration_policy.hpp). Amplitudes in m/s².

namespace swarmtwin {

/// Cue detection: a reading above background + k_sigma · noise is a cue. The robot is calibrated
/// with the endemic background and its own sensor noise (the scenario loader copies them from the
/// field and sensor). k_sigma = 20 puts the threshold at 1.2e-4 m/s² for the paper-sized field: a
/// source (5e-4 m/s² peak) is picked up within ~1.8 σ of it (≈0.6 m around, ≈1.3 m along the
/// cylinder), close enough that PSO climbs it in a few dozen steps, and a false cue from noise
/// alone is a 20 σ event.
struct CueParams {
  double background_mps2{2e-5};
  double noise_sigma_mps2{5e-6};
  double k_sigma{20.0};
  double threshold_mps2() const { return background_mps2 + k_sigma * noise_sigma_mps2; }
};

}  // namespace swarmtwin
