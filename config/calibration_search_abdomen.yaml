# Run on the penalty-contact side structure (commit 702c842, before the crushable pads).
# Search space for the belt-on-abdomen model (docs/calibration.md, "Lower shoulder-belt routing
# point on the abdomen link"): the default space (config/calibration_search.yaml) with softer
# side pads allowed, cortical thickness 0.9-1.2, and the costal arch's abdominal bottoming. Run:
#   python workflow/scripts/calibration_search.py --jobs 2 --points 120 --seed 4 \
#     --space config/calibration_search_abdomen.yaml \
#     --set buck:belt.shoulder_points.1.link=abdomen \
#     --set 'buck:belt.shoulder_points.1.point_mm=[88.5, -95.0, 153.0]' \
#     --set ribcage:soft_tissue.abdominal_bottoming_n_per_m3=2.0e7 \
#     --out results/calibration/search_abdomen.csv --doc docs/calibration_search_abdomen.md
parameters:
  door_trim_y_mm:
    bounds:
    - 360.0
    - 420.0
    why: driver centreline to door trim, derived 390 mm for a medium car (W3/2 - W20, Macey & Wardle); +-30 mm across car sizes; the arm rest moves with the trim
    targets:
    - file: buck
      key: interior.door.y_trim_mm
  d_ring_z_mm:
    bounds:
    - 570.0
    - 670.0
    why: D-ring height above the H-point, 620 mm chosen; +-50 mm is a typical height-adjuster travel
    targets:
    - file: buck
      key: belt.d_ring_mm.2
  arm_rest_protrusion_mm:
    bounds:
    - 50.0
    - 100.0
    why: production door arm rests stand ~5-10 cm proud of the trim
    targets:
    - file: buck
      key: interior.arm_rest.protrusion_mm
  arm_rest_top_mm:
    bounds:
    - 280.0
    - 360.0
    why: an 80 mm tall rest over the lower lateral ribs; with the belt point on the abdomen the torso meets it lower
    targets:
    - file: buck
      key: interior.arm_rest.z_range_mm.1
    - file: buck
      key: interior.arm_rest.z_range_mm.0
      offset: -80.0
  arm_rest_stiffness_kn_per_m:
    bounds:
    - 40.0
    - 200.0
    why: padded arm rest; down to 40 kN/m, the pad in series with the chest wall (the bottoming keeps the cage from failing there)
    targets:
    - file: buck
      key: interior.arm_rest.stiffness_kn_per_m
  arm_rest_damping_kns_per_m:
    bounds:
    - 0.3
    - 2.0
    why: foam pad damping
    targets:
    - file: buck
      key: interior.arm_rest.damping_kns_per_m
  door_stiffness_kn_per_m:
    bounds:
    - 40.0
    - 200.0
    why: padded trim; down to 40 kN/m, the trim in series with the chest wall
    targets:
    - file: buck
      key: interior.door.stiffness_kn_per_m
  door_damping_kns_per_m:
    bounds:
    - 0.3
    - 2.0
    why: foam trim damping
    targets:
    - file: buck
      key: interior.door.damping_kns_per_m
  spine_twist_range_rad:
    bounds:
    - 0.05
    - 0.3
    why: passive axial range of the lumbar and lower thoracic spine, ~2 deg per level
    targets:
    - file: buck
      key: occupant.joints.lumbar.range.2
    - file: buck
      key: occupant.joints.thoracic.range.2
  spine_twist_stiffness_nm_per_rad:
    bounds:
    - 80.0
    - 300.0
    why: passive torsional stiffness inside the range
    targets:
    - file: buck
      key: occupant.joints.lumbar.stiffness.2
    - file: buck
      key: occupant.joints.thoracic.stiffness.2
  cortical_thickness_scale:
    bounds:
    - 0.9
    - 1.2
    why: rib cortical thickness scatter (docs/ribcage.md); it moves every rib, so also the field validation
    targets:
    - file: ribcage
      key: free_parameters.cortical_thickness_scale.nominal
  intercostal_stiffness_scale:
    bounds:
    - 0.25
    - 4.0
    why: intercostal muscle stiffness (docs/ribcage.md)
    targets:
    - file: ribcage
      key: free_parameters.intercostal_stiffness_scale.nominal
  cartilage_stiffness_scale:
    bounds:
    - 0.25
    - 2.5
    why: costal cartilage modulus ~5-50 MPa
    targets:
    - file: ribcage
      key: free_parameters.cartilage_stiffness_scale.nominal
  costovertebral_stiffness_scale:
    bounds:
    - 0.25
    - 2.5
    why: costovertebral joint stiffness (docs/ribcage.md)
    targets:
    - file: ribcage
      key: free_parameters.costovertebral_stiffness_scale.nominal
  abdominal_bottoming_n_per_m3:
    bounds:
    - 5000000.0
    - 50000000.0
    why: support of the costal arch by the abdominal contents; order of rigid-bar abdominal impacts (~5-10 kN at 100-140 mm over ~0.015 m^2, i.e. ~5e6 N/m^3 and more)
    targets:
    - file: ribcage
      key: soft_tissue.abdominal_bottoming_n_per_m3
  abdominal_bottoming_onset_mm:
    bounds:
    - 25.0
    - 50.0
    why: inward depth of a costal-arch node before the abdominal contents bottom out
    targets:
    - file: ribcage
      key: soft_tissue.abdominal_bottoming_onset_mm
constraints:
  cortical_thickness_near_nominal:
    parameter: cortical_thickness_scale
    range:
    - 0.95
    - 1.05
    why: thinner cortex raises risk in every crash; the field validation (phase 4) already has the simulated AIS3+ dV50 below the field's
