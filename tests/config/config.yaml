# Tiny end-to-end configuration for the test suite (overrides config/config.yaml).
n_samples: 24
seed: 7
lhs_optimization: random-cd
risk_ages_years: [30, 70]
batch_size: 8
parameters_file: config/parameters.yaml
# Real NASS/CDS data shipped beside the repository (never copied into it); the tests resolve
# this path against the repository root.
field_data:
  nass_dir: ../shared/data/nass
validation:
  n_replicates: 10
  under_reporting_rates: [0.5, 0.7]
  winsmash_factor: 0.81
  winsmash_sd_kmh: 8.6
bolt:
  diameter_mean_mm: 10.0
  diameter_sd_mm: 1.0
  force_n: 78.53981633974483
  n_samples: 20000
  seed: 2
