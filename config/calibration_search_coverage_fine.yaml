# Vehicle-centreline yaw axis (--set buck:buck_motion.yaw_axis_mm.1=-375), since dropped for the
# driver's centreline (config/calibration_search_driver_axis.yaml, docs/calibration.md).
# Fine search around point 5 of config/calibration_search_coverage_local.yaml's run (RMSE 0.138,
# mechanism II onset as published), +-5 % of each screening range, scored on the mean DOE table
# over door shifts of -2, 0 and +2 mm:
#   python workflow/scripts/calibration_search.py --jobs 2 --points 40 --seed 33 \
#     --space config/calibration_search_coverage_fine.yaml --door-offsets-mm=-2,0,2 \
#     --set buck:buck_motion.yaw_axis_mm.1=-375 \
#     --out results/calibration/search_coverage_fine.csv --doc docs/calibration_search_coverage_fine.md
parameters:
  yaw_axis_x_mm:
    bounds:
    - 99.24514854843471
    - 124.24514854843471
    why: '+-5 % of the range of config/calibration_search_coverage.yaml around point 5 of config/calibration_search_coverage_local.yaml''s
      run; vehicle yaw axis (centre of gravity / airbag control module, on the vehicle centreline) ahead
      of the driver''s H-point: a mid-size car''s CG lies ~0.2-0.4 m ahead of the front-seat H-point;
      kept behind the steering hub (x 280 mm) so that nose-left yaw moves the airbag outboard with the
      occupant, as the thesis describes'
    targets:
    - file: buck
      key: buck_motion.yaw_axis_mm.0
  arm_rest_plateau_kn:
    bounds:
    - 5.111521919319483
    - 5.611521919319483
    why: +-5 % of the range of config/calibration_search_coverage.yaml around point 5 of config/calibration_search_coverage_local.yaml's
      run; crush force of the arm-rest foam per contact patch (abdomen, thorax); trim foams crush at ~0.2-1
      MPa, 1-5 kN on a ~50 cm^2 patch
    targets:
    - file: buck
      key: interior.arm_rest.crush.plateau_kn
  arm_rest_stroke_mm:
    bounds:
    - 20.27752181669041
    - 24.27752181669041
    why: +-5 % of the range of config/calibration_search_coverage.yaml around point 5 of config/calibration_search_coverage_local.yaml's
      run; foam crush before the arm-rest substrate, at most the rest's protrusion
    targets:
    - file: buck
      key: interior.arm_rest.crush.stroke_mm
  door_plateau_kn:
    bounds:
    - 6.460733536355068
    - 7.060733536355068
    why: +-5 % of the range of config/calibration_search_coverage.yaml around point 5 of config/calibration_search_coverage_local.yaml's
      run; crush force of the door-trim foam per contact patch
    targets:
    - file: buck
      key: interior.door.crush.plateau_kn
  door_stroke_mm:
    bounds:
    - 16.105057051480564
    - 19.105057051480564
    why: +-5 % of the range of config/calibration_search_coverage.yaml around point 5 of config/calibration_search_coverage_local.yaml's
      run; trim, foam and gap crushed before the inner door panel
    targets:
    - file: buck
      key: interior.door.crush.stroke_mm
  pad_damping_kns_per_m2:
    bounds:
    - 10.990926166354974
    - 12.0
    why: +-5 % of the range of config/calibration_search_coverage.yaml around point 5 of config/calibration_search_coverage_local.yaml's
      run; Hunt-Crossley damping of both pads (force c x crush x rate, zero at first touch)
    targets:
    - file: buck
      key: interior.arm_rest.crush.damping_kns_per_m2
    - file: buck
      key: interior.door.crush.damping_kns_per_m2
  arm_rest_protrusion_mm:
    bounds:
    - 57.53639596980142
    - 60.53639596980142
    why: +-5 % of the range of config/calibration_search_coverage.yaml around point 5 of config/calibration_search_coverage_local.yaml's
      run; production door arm rests stand ~5-10 cm proud of the trim
    targets:
    - file: buck
      key: interior.arm_rest.protrusion_mm
  arm_rest_top_mm:
    bounds:
    - 326.2355164800959
    - 332.2355164800959
    why: +-5 % of the range of config/calibration_search_coverage.yaml around point 5 of config/calibration_search_coverage_local.yaml's
      run; an 80 mm tall rest over the lateral ribs 9-11
    targets:
    - file: buck
      key: interior.arm_rest.z_range_mm.1
    - file: buck
      key: interior.arm_rest.z_range_mm.0
      offset: -80.0
  door_trim_y_mm:
    bounds:
    - 370.7011122460793
    - 374.7011122460793
    why: '+-5 % of the range of config/calibration_search_coverage.yaml around point 5 of config/calibration_search_coverage_local.yaml''s
      run; driver centreline to door trim: 390 mm derived for a medium car (W3/2 - W20, Macey & Wardle),
      350 mm in a medium SUV; the arm rest moves with the trim'
    targets:
    - file: buck
      key: interior.door.y_trim_mm
  cortical_thickness_scale:
    bounds:
    - 1.0070036217184104
    - 1.0270036217184104
    why: '+-5 % of the range of config/calibration_search_coverage.yaml around point 5 of config/calibration_search_coverage_local.yaml''s
      run; rib cortical thickness, 0.9-1.1 x the 1.4 mm mean (Holcombe et al. 2019: 0.9-2.6 mm); it moves
      every rib, so also the field validation'
    targets:
    - file: ribcage
      key: free_parameters.cortical_thickness_scale.nominal
  arm_to_chest_share:
    bounds:
    - 0.9452336052280129
    - 1.0
    why: +-5 % of the range of config/calibration_search_coverage.yaml around point 5 of config/calibration_search_coverage_local.yaml's
      run; share of a door load on the upper arm that presses the arm onto the lateral chest (the rest
      goes through the shoulder)
    targets:
    - file: buck
      key: interior.arm_to_chest_share
