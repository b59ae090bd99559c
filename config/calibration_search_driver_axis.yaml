# Search with the yaw axis on the driver's centreline (buck_motion.yaw_axis_mm [x, 0]; the
# vehicle-centreline axis of config/calibration_search_coverage*.yaml moved the hub rearward with
# yaw and reversed the published effect of removing yaw, docs/calibration.md): +-8 % of each
# screening range around point 7 of config/calibration_search_coverage_fine.yaml, one door
# placement:
#   python workflow/scripts/calibration_search.py --jobs 2 --points 50 --seed 34 \
#     --space config/calibration_search_driver_axis.yaml \
#     --out results/calibration/search_driver_axis.csv --doc docs/calibration_search_driver_axis.md
parameters:
  yaw_axis_x_mm:
    bounds:
    - 81.07348903622487
    - 121.07348903622487
    why: '+-8 % of the range of config/calibration_search_coverage.yaml around point 7 of config/calibration_search_coverage_fine.yaml''s
      run; yaw axis on the driver''s centreline (y 0), ahead of the H-point over the seated occupant''s
      thighs and behind the steering hub (x 280 mm): the buck turns around the occupant and nose-left
      yaw carries the airbag outboard with it (study.md)'
    targets:
    - file: buck
      key: buck_motion.yaw_axis_mm.0
  arm_rest_plateau_kn:
    bounds:
    - 4.771967892766445
    - 5.5719678927664456
    why: +-8 % of the range of config/calibration_search_coverage.yaml around point 7 of config/calibration_search_coverage_fine.yaml's
      run; crush force of the arm-rest foam per contact patch (abdomen, thorax); trim foams crush at ~0.2-1
      MPa, 1-5 kN on a ~50 cm^2 patch
    targets:
    - file: buck
      key: interior.arm_rest.crush.plateau_kn
  arm_rest_stroke_mm:
    bounds:
    - 17.535780355563897
    - 23.935780355563896
    why: +-8 % of the range of config/calibration_search_coverage.yaml around point 7 of config/calibration_search_coverage_fine.yaml's
      run; foam crush before the arm-rest substrate, at most the rest's protrusion
    targets:
    - file: buck
      key: interior.arm_rest.crush.stroke_mm
  door_plateau_kn:
    bounds:
    - 6.5733966413713745
    - 7.533396641371375
    why: +-8 % of the range of config/calibration_search_coverage.yaml around point 7 of config/calibration_search_coverage_fine.yaml's
      run; crush force of the door-trim foam per contact patch
    targets:
    - file: buck
      key: interior.door.crush.plateau_kn
  door_stroke_mm:
    bounds:
    - 15.0
    - 19.38622003247142
    why: +-8 % of the range of config/calibration_search_coverage.yaml around point 7 of config/calibration_search_coverage_fine.yaml's
      run; trim, foam and gap crushed before the inner door panel
    targets:
    - file: buck
      key: interior.door.crush.stroke_mm
  pad_damping_kns_per_m2:
    bounds:
    - 10.242236719747734
    - 12.0
    why: +-8 % of the range of config/calibration_search_coverage.yaml around point 7 of config/calibration_search_coverage_fine.yaml's
      run; Hunt-Crossley damping of both pads (force c x crush x rate, zero at first touch)
    targets:
    - file: buck
      key: interior.arm_rest.crush.damping_kns_per_m2
    - file: buck
      key: interior.door.crush.damping_kns_per_m2
  arm_rest_protrusion_mm:
    bounds:
    - 55.46586389349234
    - 60.26586389349234
    why: +-8 % of the range of config/calibration_search_coverage.yaml around point 7 of config/calibration_search_coverage_fine.yaml's
      run; production door arm rests stand ~5-10 cm proud of the trim
    targets:
    - file: buck
      key: interior.arm_rest.protrusion_mm
  arm_rest_top_mm:
    bounds:
    - 325.0032748387866
    - 334.6032748387866
    why: +-8 % of the range of config/calibration_search_coverage.yaml around point 7 of config/calibration_search_coverage_fine.yaml's
      run; an 80 mm tall rest over the lateral ribs 9-11
    targets:
    - file: buck
      key: interior.arm_rest.z_range_mm.1
    - file: buck
      key: interior.arm_rest.z_range_mm.0
      offset: -80.0
  door_trim_y_mm:
    bounds:
    - 368.3628689081816
    - 374.7628689081816
    why: '+-8 % of the range of config/calibration_search_coverage.yaml around point 7 of config/calibration_search_coverage_fine.yaml''s
      run; driver centreline to door trim: 390 mm derived for a medium car (W3/2 - W20, Macey & Wardle),
      350 mm in a medium SUV; the arm rest moves with the trim'
    targets:
    - file: buck
      key: interior.door.y_trim_mm
  cortical_thickness_scale:
    bounds:
    - 0.9940376437392207
    - 1.0260376437392207
    why: '+-8 % of the range of config/calibration_search_coverage.yaml around point 7 of config/calibration_search_coverage_fine.yaml''s
      run; rib cortical thickness, 0.9-1.1 x the 1.4 mm mean (Holcombe et al. 2019: 0.9-2.6 mm); it moves
      every rib, so also the field validation'
    targets:
    - file: ribcage
      key: free_parameters.cortical_thickness_scale.nominal
  arm_to_chest_share:
    bounds:
    - 0.8768783542142774
    - 1.0
    why: +-8 % of the range of config/calibration_search_coverage.yaml around point 7 of config/calibration_search_coverage_fine.yaml's
      run; share of a door load on the upper arm that presses the arm onto the lateral chest (the rest
      goes through the shoulder)
    targets:
    - file: buck
      key: interior.arm_to_chest_share
