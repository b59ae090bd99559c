# Vehicle-centreline yaw axis (--set buck:buck_motion.yaw_axis_mm.1=-375), since dropped for the
# driver's centreline (config/calibration_search_driver_axis.yaml, docs/calibration.md).
# Local search around point 42 of config/calibration_search_coverage.yaml's screening run
# (RMSE 0.187; +-12 % of each range, clipped to it), one door placement:
#   python workflow/scripts/calibration_search.py --jobs 2 --points 60 --seed 32 \
#     --space config/calibration_search_coverage_local.yaml \
#     --set buck:buck_motion.yaw_axis_mm.1=-375 \
#     --out results/calibration/search_coverage_local.csv --doc docs/calibration_search_coverage_local.md
parameters:
  yaw_axis_x_mm:
    bounds:
    - 79.12922833295593
    - 139.12922833295593
    why: '+-12% of the range of config/calibration_search_coverage.yaml around its point 42; vehicle yaw
      axis (centre of gravity / airbag control module, on the vehicle centreline) ahead of the driver''s
      H-point: a mid-size car''s CG lies ~0.2-0.4 m ahead of the front-seat H-point; kept behind the steering
      hub (x 280 mm) so that nose-left yaw moves the airbag outboard with the occupant, as the thesis
      describes'
    targets:
    - file: buck
      key: buck_motion.yaw_axis_mm.0
  arm_rest_plateau_kn:
    bounds:
    - 5.337395771963834
    - 6.0
    why: +-12% of the range of config/calibration_search_coverage.yaml around its point 42; crush force
      of the arm-rest foam per contact patch (abdomen, thorax); trim foams crush at ~0.2-1 MPa, 1-5 kN
      on a ~50 cm^2 patch
    targets:
    - file: buck
      key: interior.arm_rest.crush.plateau_kn
  arm_rest_stroke_mm:
    bounds:
    - 18.00323493314369
    - 27.603234933143693
    why: +-12% of the range of config/calibration_search_coverage.yaml around its point 42; foam crush
      before the arm-rest substrate, at most the rest's protrusion
    targets:
    - file: buck
      key: interior.arm_rest.crush.stroke_mm
  door_plateau_kn:
    bounds:
    - 6.564833207581823
    - 8.0
    why: +-12% of the range of config/calibration_search_coverage.yaml around its point 42; crush force
      of the door-trim foam per contact patch
    targets:
    - file: buck
      key: interior.door.crush.plateau_kn
  door_stroke_mm:
    bounds:
    - 16.799046629953104
    - 23.999046629953106
    why: +-12% of the range of config/calibration_search_coverage.yaml around its point 42; trim, foam
      and gap crushed before the inner door panel
    targets:
    - file: buck
      key: interior.door.crush.stroke_mm
  pad_damping_kns_per_m2:
    bounds:
    - 9.633755866973006
    - 12.0
    why: +-12% of the range of config/calibration_search_coverage.yaml around its point 42; Hunt-Crossley
      damping of both pads (force c x crush x rate, zero at first touch)
    targets:
    - file: buck
      key: interior.arm_rest.crush.damping_kns_per_m2
    - file: buck
      key: interior.door.crush.damping_kns_per_m2
  arm_rest_protrusion_mm:
    bounds:
    - 54.687031506775384
    - 61.887031506775386
    why: +-12% of the range of config/calibration_search_coverage.yaml around its point 42; production
      door arm rests stand ~5-10 cm proud of the trim
    targets:
    - file: buck
      key: interior.arm_rest.protrusion_mm
  arm_rest_top_mm:
    bounds:
    - 320.2070941356272
    - 334.60709413562716
    why: +-12% of the range of config/calibration_search_coverage.yaml around its point 42; an 80 mm tall
      rest over the lateral ribs 9-11
    targets:
    - file: buck
      key: interior.arm_rest.z_range_mm.1
    - file: buck
      key: interior.arm_rest.z_range_mm.0
      offset: -80.0
  door_trim_y_mm:
    bounds:
    - 371.2211682577202
    - 380.8211682577202
    why: '+-12% of the range of config/calibration_search_coverage.yaml around its point 42; driver centreline
      to door trim: 390 mm derived for a medium car (W3/2 - W20, Macey & Wardle), 350 mm in a medium SUV;
      the arm rest moves with the trim'
    targets:
    - file: buck
      key: interior.door.y_trim_mm
  cortical_thickness_scale:
    bounds:
    - 0.977138587623307
    - 1.025138587623307
    why: '+-12% of the range of config/calibration_search_coverage.yaml around its point 42; rib cortical
      thickness, 0.9-1.1 x the 1.4 mm mean (Holcombe et al. 2019: 0.9-2.6 mm); it moves every rib, so
      also the field validation'
    targets:
    - file: ribcage
      key: free_parameters.cortical_thickness_scale.nominal
  arm_to_chest_share:
    bounds:
    - 0.8692823825322328
    - 1.0
    why: +-12% of the range of config/calibration_search_coverage.yaml around its point 42; share of a
      door load on the upper arm that presses the arm onto the lateral chest (the rest goes through the
      shoulder)
    targets:
    - file: buck
      key: interior.arm_to_chest_share
