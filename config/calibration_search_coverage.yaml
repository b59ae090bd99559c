# Vehicle-centreline yaw axis (--set buck:buck_motion.yaw_axis_mm.1=-375), since dropped for the
# driver's centreline (config/calibration_search_driver_axis.yaml, docs/calibration.md).
# Search after two changes to the model: the vehicle yaw axis on the vehicle centreline ahead of
# the H-point (buck_motion.yaw_axis_mm = [x, -375], x searched) instead of at the resting thorax,
# and side-pad footprints that load the ribs only with the part of them on the cage
# (ribcage.loads.FULL_FOOTPRINT_COVERAGE). Bounds are the global ones of
# config/calibration_search.yaml, narrowed where its runs never went (strokes, damping).
# Screening run, one door placement:
#   python workflow/scripts/calibration_search.py --jobs 2 --points 120 --seed 31 \
#     --space config/calibration_search_coverage.yaml \
#     --set buck:buck_motion.yaw_axis_mm.1=-375 \
#     --out results/calibration/search_coverage.csv --doc docs/calibration_search_coverage.md
parameters:
  yaw_axis_x_mm:
    bounds:
    - 0.0
    - 250.0
    why: 'vehicle yaw axis (centre of gravity / airbag control module, on the vehicle centreline) ahead
      of the driver''s H-point: a mid-size car''s CG lies ~0.2-0.4 m ahead of the front-seat H-point;
      kept behind the steering hub (x 280 mm) so that nose-left yaw moves the airbag outboard with the
      occupant, as the thesis describes'
    targets:
    - file: buck
      key: buck_motion.yaw_axis_mm.0
  arm_rest_plateau_kn:
    bounds:
    - 1.0
    - 6.0
    why: crush force of the arm-rest foam per contact patch (abdomen, thorax); trim foams crush at ~0.2-1
      MPa, 1-5 kN on a ~50 cm^2 patch
    targets:
    - file: buck
      key: interior.arm_rest.crush.plateau_kn
  arm_rest_stroke_mm:
    bounds:
    - 10.0
    - 50.0
    why: foam crush before the arm-rest substrate, at most the rest's protrusion
    targets:
    - file: buck
      key: interior.arm_rest.crush.stroke_mm
  door_plateau_kn:
    bounds:
    - 2.0
    - 8.0
    why: crush force of the door-trim foam per contact patch
    targets:
    - file: buck
      key: interior.door.crush.plateau_kn
  door_stroke_mm:
    bounds:
    - 15.0
    - 45.0
    why: trim, foam and gap crushed before the inner door panel
    targets:
    - file: buck
      key: interior.door.crush.stroke_mm
  pad_damping_kns_per_m2:
    bounds:
    - 0.0
    - 12.0
    why: Hunt-Crossley damping of both pads (force c x crush x rate, zero at first touch)
    targets:
    - file: buck
      key: interior.arm_rest.crush.damping_kns_per_m2
    - file: buck
      key: interior.door.crush.damping_kns_per_m2
  arm_rest_protrusion_mm:
    bounds:
    - 50.0
    - 80.0
    why: production door arm rests stand ~5-10 cm proud of the trim
    targets:
    - file: buck
      key: interior.arm_rest.protrusion_mm
  arm_rest_top_mm:
    bounds:
    - 300.0
    - 360.0
    why: an 80 mm tall rest over the lateral ribs 9-11
    targets:
    - file: buck
      key: interior.arm_rest.z_range_mm.1
    - file: buck
      key: interior.arm_rest.z_range_mm.0
      offset: -80.0
  door_trim_y_mm:
    bounds:
    - 360.0
    - 400.0
    why: 'driver centreline to door trim: 390 mm derived for a medium car (W3/2 - W20, Macey & Wardle),
      350 mm in a medium SUV; the arm rest moves with the trim'
    targets:
    - file: buck
      key: interior.door.y_trim_mm
  cortical_thickness_scale:
    bounds:
    - 0.9
    - 1.1
    why: 'rib cortical thickness, 0.9-1.1 x the 1.4 mm mean (Holcombe et al. 2019: 0.9-2.6 mm); it moves
      every rib, so also the field validation'
    targets:
    - file: ribcage
      key: free_parameters.cortical_thickness_scale.nominal
  arm_to_chest_share:
    bounds:
    - 0.0
    - 1.0
    why: share of a door load on the upper arm that presses the arm onto the lateral chest (the rest goes
      through the shoulder)
    targets:
    - file: buck
      key: interior.arm_to_chest_share
