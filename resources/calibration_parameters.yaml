# The calibrated parameters of config/buck.yaml and config/ribcage.yaml: the range each was
# calibrated inside and where that range comes from. The values themselves are read from the
# configs by the `calibration` target (stochbuck.mechanisms.calibration -> docs/calibration.md);
# how they were found is in docs/history.md. `key` is a dotted path into the config file, an
# integer picks a list element; `range` is [low, high] in `unit`.
parameters:
  - {file: buck, key: buck_motion.yaw_axis_mm.0, range: [0, 250], unit: mm ahead of the H-point,
     basis: "yaw axis on the driver's centreline (y 0) over the thighs, behind the steering hub (x 280 mm)"}
  - {file: buck, key: interior.door.y_trim_mm, range: [360, 420], unit: mm from the driver centreline,
     basis: "W3/2 - W20 is 390 mm in a medium car, 350 mm in a medium SUV (Macey & Wardle)"}
  - {file: buck, key: interior.door.crush.plateau_kn, range: [2, 8], unit: kN,
     basis: crush force of the door-trim foam per contact patch}
  - {file: buck, key: interior.door.crush.stroke_mm, range: [15, 60], unit: mm,
     basis: "trim, foam and gap crushed before the inner door panel"}
  - {file: buck, key: interior.door.crush.panel_stiffness_kn_per_m, range: [300, 2000], unit: kN/m,
     basis: inner door panel behind the foam (bottoming)}
  - {file: buck, key: interior.door.crush.damping_kns_per_m2, range: [0, 20], unit: kNs/m^2,
     basis: "Hunt-Crossley damping of the door foam (zero at first touch)"}
  - {file: buck, key: interior.arm_rest.protrusion_mm, range: [50, 100], unit: mm proud of the trim,
     basis: production door arm rests stand ~5-10 cm proud of the trim}
  - {file: buck, key: interior.arm_rest.z_range_mm.1, range: [300, 360], unit: mm above the H-point,
     basis: "top of an 80 mm tall rest (z_range_mm[0] = top - 80) over the lateral ribs 9-11"}
  - {file: buck, key: interior.arm_rest.stiffness_kn_per_m, range: [100, 400], unit: kN/m,
     basis: elastic rise of the arm-rest foam before its crush plateau}
  - {file: buck, key: interior.arm_rest.crush.plateau_kn, range: [1, 6], unit: kN,
     basis: "trim foams crush at ~0.2-1 MPa, 1-5 kN on a ~50 cm^2 patch"}
  - {file: buck, key: interior.arm_rest.crush.panel_stiffness_kn_per_m, range: [300, 2000], unit: kN/m,
     basis: arm-rest substrate behind the foam (bottoming)}
  - {file: buck, key: interior.arm_rest.crush.damping_kns_per_m2, range: [0, 20], unit: kNs/m^2,
     basis: "Hunt-Crossley damping of the arm-rest foam (zero at first touch)"}
  - {file: buck, key: interior.arm_rest.crush.stroke_mm, range: [10, 60], unit: mm,
     basis: "foam crush before the arm-rest substrate, at most the rest's protrusion"}
  - {file: buck, key: interior.arm_to_chest_share, range: [0, 1], unit: "-",
     basis: share of a door load on the upper arm that presses the arm onto the lateral chest}
  - {file: buck, key: occupant.joints.lumbar.range.2, range: [0.05, 0.3], unit: rad,
     basis: "passive axial range of L1-S1, ~2 deg per level (White & Panjabi)"}
  - {file: buck, key: occupant.joints.thoracic.range.2, range: [0.05, 0.3], unit: rad,
     basis: "the lower thoracic levels, ~2 deg each; the upper thoracic twist is inside the rigid thorax"}
  - {file: buck, key: occupant.joints.lumbar.stiffness.2, range: [80, 300], unit: Nm/rad,
     basis: passive torsional stiffness inside the range}
  - {file: buck, key: occupant.joints.thoracic.stiffness.2, range: [80, 300], unit: Nm/rad,
     basis: passive torsional stiffness inside the range}
  - {file: ribcage, key: free_parameters.cortical_thickness_scale.nominal, range: [0.9, 1.1], unit: x 1.4 mm,
     basis: "rib cortical thickness, Holcombe et al. 2019: 0.9-2.6 mm; it moves every rib, so also the field validation"}
