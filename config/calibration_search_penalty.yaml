# Search space of the penalty-contact side structure (before the crushable pads; the model of
# commit 702c842, RMSE 0.283): door and arm-rest contact stiffness and damping, arm-rest geometry,
# door trim position, D-ring height, spine twist, rib-cage free parameters. Its 200-point run
# (seed 1) is docs/calibration_search_penalty.md. On the current model the damping keys no
# longer reach the trunk (the crushable pads replace that contact), so rerun it from that commit.
parameters:
  door_trim_y_mm:
    bounds: [360.0, 420.0]
    why: driver centreline to door trim, derived 390 mm for a medium car (W3/2 - W20, Macey & Wardle); +-30 mm across car sizes; the arm rest moves with the trim
    targets:
      - {file: buck, key: interior.door.y_trim_mm}
  d_ring_z_mm:
    bounds: [570.0, 670.0]
    why: D-ring height above the H-point, 620 mm chosen; +-50 mm is a typical height-adjuster travel
    targets:
      - {file: buck, key: belt.d_ring_mm.2}
  arm_rest_protrusion_mm:
    bounds: [50.0, 100.0]
    why: production door arm rests stand ~5-10 cm proud of the trim
    targets:
      - {file: buck, key: interior.arm_rest.protrusion_mm}
  arm_rest_top_mm:
    bounds: [300.0, 360.0]
    why: an 80 mm tall rest over the lateral ribs 9-11 (below 300 mm it met floating rib 12)
    targets:
      - {file: buck, key: interior.arm_rest.z_range_mm.1}
      - {file: buck, key: interior.arm_rest.z_range_mm.0, offset: -80.0}
  arm_rest_stiffness_kn_per_m:
    bounds: [80.0, 200.0]
    why: padded arm rest on the inner door panel (60 let the trunk sink into it)
    targets:
      - {file: buck, key: interior.arm_rest.stiffness_kn_per_m}
  arm_rest_damping_kns_per_m:
    bounds: [0.5, 2.0]
    why: foam pad damping
    targets:
      - {file: buck, key: interior.arm_rest.damping_kns_per_m}
  door_stiffness_kn_per_m:
    bounds: [75.0, 200.0]
    why: padded trim over the inner door panel
    targets:
      - {file: buck, key: interior.door.stiffness_kn_per_m}
  door_damping_kns_per_m:
    bounds: [0.5, 2.0]
    why: foam trim damping
    targets:
      - {file: buck, key: interior.door.damping_kns_per_m}
  spine_twist_range_rad:
    bounds: [0.05, 0.3]
    why: passive axial range of the lumbar and lower thoracic spine, ~2 deg per level
    targets:
      - {file: buck, key: occupant.joints.lumbar.range.2}
      - {file: buck, key: occupant.joints.thoracic.range.2}
  spine_twist_stiffness_nm_per_rad:
    bounds: [80.0, 300.0]
    why: passive torsional stiffness inside the range
    targets:
      - {file: buck, key: occupant.joints.lumbar.stiffness.2}
      - {file: buck, key: occupant.joints.thoracic.stiffness.2}
  cortical_thickness_scale:
    bounds: [0.7, 1.2]
    why: rib cortical thickness scatter (docs/ribcage.md); it moves every rib, so also the field validation
    targets:
      - {file: ribcage, key: free_parameters.cortical_thickness_scale.nominal}
  intercostal_stiffness_scale:
    bounds: [0.25, 4.0]
    why: intercostal muscle stiffness (docs/ribcage.md)
    targets:
      - {file: ribcage, key: free_parameters.intercostal_stiffness_scale.nominal}
  cartilage_stiffness_scale:
    bounds: [0.25, 2.5]
    why: costal cartilage modulus ~5-50 MPa
    targets:
      - {file: ribcage, key: free_parameters.cartilage_stiffness_scale.nominal}
  costovertebral_stiffness_scale:
    bounds: [0.25, 2.5]
    why: costovertebral joint stiffness (docs/ribcage.md)
    targets:
      - {file: ribcage, key: free_parameters.costovertebral_stiffness_scale.nominal}

# Sub-regions reported separately: the best point that also satisfies each (a parameter held
# near its nominal value for a reason outside the DOE).
constraints:
  cortical_thickness_near_nominal:
    parameter: cortical_thickness_scale
    range: [0.95, 1.05]
    why: thinner cortex raises risk in every crash; the field validation (phase 4) already has the simulated AIS3+ dV50 below the field's
