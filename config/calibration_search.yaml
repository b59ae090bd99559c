# Earlier model: this search (and its report) ran with the yaw axis at the resting thorax
# (buck_motion.yaw_axis_mm [-200, 0]) and before pad footprints were limited to their part on the
# cage (ribcage.loads.FULL_FOOTPRINT_COVERAGE); rerun now, it varies the current model. The
# configs' calibration: config/calibration_search_coverage*.yaml.
# Bounded search space for the phase-5 calibration (workflow/scripts/calibration_search.py) of
# the crushable side structure (buck/padding.py): door and arm-rest foam (plateau, stroke, panel,
# damping), arm-rest geometry, door trim position, the arm-to-chest share, the spine's axial twist
# and the rib cortex. docs/calibration_search.md is its 80-point run:
#   python workflow/scripts/calibration_search.py --jobs 2 --points 80 --seed 12
# Each parameter is one number drawn from a Latin hypercube inside `bounds` and written to every
# `targets` entry (config file `buck` = config/buck.yaml or `ribcage` = config/ribcage.yaml,
# dotted key, list elements by index, optional additive `offset` in the key's unit). The
# rib-cage free parameters must also lie inside ribcage.yaml's own `bounds`.
parameters:
  arm_rest_plateau_kn:
    bounds:
    - 1.0
    - 6.0
    why: crush force of the arm-rest foam per contact patch (abdomen, thorax); trim foams crush at
      ~0.2-1 MPa, 1-5 kN on a ~50 cm^2 patch
    targets:
    - file: buck
      key: interior.arm_rest.crush.plateau_kn
  arm_rest_stroke_mm:
    bounds:
    - 10.0
    - 60.0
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
    - 60.0
    why: trim, foam and gap crushed before the inner door panel
    targets:
    - file: buck
      key: interior.door.crush.stroke_mm
  pad_damping_kns_per_m2:
    bounds:
    - 0.0
    - 20.0
    why: Hunt-Crossley damping of both pads (force c x crush x rate, zero at first touch)
    targets:
    - file: buck
      key: interior.arm_rest.crush.damping_kns_per_m2
    - file: buck
      key: interior.door.crush.damping_kns_per_m2
  arm_rest_stiffness_kn_per_m:
    bounds:
    - 100.0
    - 400.0
    why: elastic rise of the arm-rest foam before its plateau
    targets:
    - file: buck
      key: interior.arm_rest.stiffness_kn_per_m
  arm_rest_protrusion_mm:
    bounds:
    - 50.0
    - 95.0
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
    - 420.0
    why: 'driver centreline to door trim: 390 mm derived for a medium car (W3/2 - W20, Macey & Wardle),
      350 mm in a medium SUV; the arm rest moves with the trim'
    targets:
    - file: buck
      key: interior.door.y_trim_mm
  spine_twist_range_rad:
    bounds:
    - 0.05
    - 0.3
    why: passive axial range of the lumbar and lower thoracic spine, ~2 deg per level (White & Panjabi)
    targets:
    - file: buck
      key: occupant.joints.lumbar.range.2
    - file: buck
      key: occupant.joints.thoracic.range.2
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
  pad_panel_stiffness_kn_per_m:
    bounds:
    - 300.0
    - 2000.0
    why: inner door panel / arm-rest substrate behind the foam (bottoming)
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
