# Earlier model: this search (and its report) ran with the yaw axis at the resting thorax
# (buck_motion.yaw_axis_mm [-200, 0]) and before pad footprints were limited to their part on the
# cage (ribcage.loads.FULL_FOOTPRINT_COVERAGE); rerun now, it varies the current model. The
# configs' calibration: config/calibration_search_coverage*.yaml.
# Local search around the calibrated point (point 14 of config/calibration_search.yaml's run,
# RMSE 0.137): +-10 % of each global range. Scored on the mean DOE table over door-trim shifts
# of -2, 0 and +2 mm (threshold cells swing with millimetres of placement):
#   python workflow/scripts/calibration_search.py --jobs 2 --points 40 --seed 15 \
#     --space config/calibration_search_local.yaml --door-offsets-mm=-2,0,2 \
#     --out results/calibration/search_local.csv --doc docs/calibration_search_local.md
parameters:
  arm_rest_plateau_kn:
    bounds:
    - 2.3444397063612037
    - 3.3444397063612037
    why: +-10 % of the global range around point 14 of the 80-point search
    targets:
    - file: buck
      key: interior.arm_rest.crush.plateau_kn
  arm_rest_stroke_mm:
    bounds:
    - 30.89000691289182
    - 40.89000691289182
    why: +-10 % of the global range around point 14 of the 80-point search
    targets:
    - file: buck
      key: interior.arm_rest.crush.stroke_mm
  door_plateau_kn:
    bounds:
    - 4.6264198711213265
    - 5.8264198711213275
    why: +-10 % of the global range around point 14 of the 80-point search
    targets:
    - file: buck
      key: interior.door.crush.plateau_kn
  door_stroke_mm:
    bounds:
    - 17.595990711033274
    - 26.595990711033274
    why: +-10 % of the global range around point 14 of the 80-point search
    targets:
    - file: buck
      key: interior.door.crush.stroke_mm
  pad_damping_kns_per_m2:
    bounds:
    - 5.485701036403556
    - 9.485701036403556
    why: +-10 % of the global range around point 14 of the 80-point search
    targets:
    - file: buck
      key: interior.arm_rest.crush.damping_kns_per_m2
    - file: buck
      key: interior.door.crush.damping_kns_per_m2
  arm_rest_stiffness_kn_per_m:
    bounds:
    - 320.55790681837686
    - 380.55790681837686
    why: +-10 % of the global range around point 14 of the 80-point search
    targets:
    - file: buck
      key: interior.arm_rest.stiffness_kn_per_m
  arm_rest_protrusion_mm:
    bounds:
    - 50.0
    - 58.99578299320055
    why: +-10 % of the global range around point 14 of the 80-point search
    targets:
    - file: buck
      key: interior.arm_rest.protrusion_mm
  arm_rest_top_mm:
    bounds:
    - 306.5987104606656
    - 318.5987104606656
    why: +-10 % of the global range around point 14 of the 80-point search
    targets:
    - file: buck
      key: interior.arm_rest.z_range_mm.1
    - file: buck
      key: interior.arm_rest.z_range_mm.0
      offset: -80.0
  door_trim_y_mm:
    bounds:
    - 366.29810325731825
    - 378.29810325731825
    why: +-10 % of the global range around point 14 of the 80-point search
    targets:
    - file: buck
      key: interior.door.y_trim_mm
  spine_twist_range_rad:
    bounds:
    - 0.05
    - 0.09919590305426981
    why: +-10 % of the global range around point 14 of the 80-point search
    targets:
    - file: buck
      key: occupant.joints.lumbar.range.2
    - file: buck
      key: occupant.joints.thoracic.range.2
  cortical_thickness_scale:
    bounds:
    - 0.9
    - 1.0
    why: 0.9-1.0 (point 14 has 0.915)
    targets:
    - file: ribcage
      key: free_parameters.cortical_thickness_scale.nominal
  arm_to_chest_share:
    bounds:
    - 0.33810532890754086
    - 0.5381053289075408
    why: +-10 % of the global range around point 14 of the 80-point search
    targets:
    - file: buck
      key: interior.arm_to_chest_share
  pad_panel_stiffness_kn_per_m:
    bounds:
    - 1593.6509078021372
    - 1933.6509078021372
    why: +-10 % of the global range around point 14 of the 80-point search
    targets:
    - file: buck
      key: interior.arm_rest.crush.panel_stiffness_kn_per_m
    - file: buck
      key: interior.door.crush.panel_stiffness_kn_per_m
constraints:
  cortical_thickness_near_nominal:
    parameter: cortical_thickness_scale
    range:
    - 0.95
    - 1.05
    why: thinner cortex raises risk in every crash; the phase-4 validation has the simulated AIS3+ dV50
      below the field's
