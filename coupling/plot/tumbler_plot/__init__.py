"""The figures of a Tumbler run's HDF5 result file, one module per figure.

    common        reading (datasets, attributes, units), the footer and the saving of a figure
    reference     the pilot mill's published reference figures (reference/pilot_mill.json)
    power         power.png
    spectra       spectra.png
    charge_field  charge_field.png
    signature     signature_lifter_<k>.png
    wear          wear_profile.png
    liner_stress  liner_stress.png
    energy        energy.png
    cli           the command line of plot_run.py

HDF5 layout written by the Tumbler run (every dataset has an attribute "units";
where a dataset's unit differs from the one below by a prefix (mm, kN, MPa,
...) it is converted; a unit the script does not know is taken to be the one
below, with a warning on stderr):

    /case/parameters            string: the case file text
    /case                       attrs: tumbler_version, backend, precision, device (strings),
                                liner ("rigid" | "deformable"; coupled runs)
    /time_series/time           [s]
    /time_series/revolutions    [-] (shell angle / 2 pi)
    /time_series/torque         [N m] torque of the charge on the shell about the axis
                                (negative: resists rotation)
    /time_series/power          [W] drive power for the simulated length = -torque * omega
    /time_series/power_full_length [W] scaled to the mill's full length
    /power/revolution_mean      [W] full-length mean power of each completed revolution
    /power                      attrs: mean_net_power_W (full length, from the 2nd
                                revolution on or all if fewer), slice_length_m, full_length_m
    /spectra/bin_edges          [J] (bins+1 edges, log-spaced)
    /spectra/<pair>/normal_count, normal_energy, shear_count, shear_energy
                                (per bin; <pair> like "ball-ball", "ball-liner")
    /spectra/<pair>             attrs: useful_share (fraction of normal energy in
                                collisions above the threshold), useful_count,
                                total_normal_energy_J, total_shear_energy_J
    /spectra                    attrs: useful_threshold_J
    /charge_field/radius_edges [m], /charge_field/angle_edges_deg [deg, sensor convention],
    /charge_field/solid_fraction (matrix n_radius x n_angle),
    /charge_field/velocity_radial, /charge_field/velocity_tangential [m/s]
    /charge_field               attrs: toe_angle_deg, shoulder_angle_deg, samples

  Coupled runs (each group optional):
    /sensors/lifter_<k>/time [s], angle_deg [deg] (sensor convention, in [0, 360)),
        revolution [1] (unwrapped revolutions of the lifter since full speed),
        deflection [m] (tip minus base along the lifter's tangential direction),
        contact_force [N] (magnitude of the charge's force on the lifter),
        contact_force_tangential, contact_force_radial,
        section_force_tangential, section_force_radial [N], strain [1] (virtual gauge);
        forces per simulated slice
    /sensors/lifter_<k>         attrs: lifter, scale_to_full_length (full / slice length)
    /sensors/lifter_<k>/by_angle/angle_deg [deg] (bin centres 0.5 .. 359.5) and, for
        q in deflection, contact_force, section_force_tangential, strain:
        q_mean, q_spread (std over revolutions), q_min, q_max (NaN in a bin without data)
    /sensors/lifter_<k>/by_angle  attrs: first_revolution, revolutions_used
    /sensors/lifter_<k>/features  attrs: found (0/1), toe_deg, shoulder_deg,
        largest_peak_deg, largest_peak_height, peak_spacing_deg, baseline, noise,
        message, signal (the series and its sign, e.g. "-deflection");
        datasets peak_deg, peak_height, segment_start_deg, segment_end_deg (7: S1..S7)
    /liner_stress/time [s], max_von_mises [Pa] (largest cell von Mises over the liner),
        revolution_max_von_mises [Pa] (one per revolution),
        points/point_<i>/von_mises, pressure [Pa], strain [1] (at the same times)
    /liner_stress/points/point_<i>  attrs: position (3 doubles) [m]
    /wear/ (n contact-surface triangles) centroid (n x 3) [m], area [m^2],
        part [1] (0 plate, 1 leading_side, 2 leading_chamfer, 3 top, 4 trailing_chamfer,
        5 trailing_side, 6 fillet, -1 unknown), lifter [1] (nearest lifter),
        pitch_coordinate [m] (arc length along the profile from the middle of the plate
        before that lifter: plate, trailing face, top, leading face, plate: along the rotation),
        normal_impulse, shear_impulse [N s], normal_work, shear_work,
        normal_dissipation, shear_dissipation, impact_excess_energy,
        impact_angle_energy [J], impact_count [1], sliding_load [N m],
        behind_face_steps [1], archard_volume [m^3], mean_pressure, mean_shear_stress [Pa]
    /wear                       attrs: duration_s, archard_specific_wear_rate [m^3/(N m)],
                                part_names (comma-separated, in id order), pitch_length_m
    /energy/ (one entry per completed revolution) drive_work, contact_dissipation,
        rubber_dissipation, charge_energy_change, liner_energy_change, liner_work,
        residual [J], relative_residual [1]

Conventions used in the plots:
  * Revolution i (i = 1, 2, ...) spans revolutions [r0 + i - 1, r0 + i] of
    /time_series/revolutions, r0 being its first sample; its time interval
    is found by interpolation. /power/revolution_mean and
    /liner_stress/revolution_max_von_mises are drawn over these intervals.
  * Sensor angle: 0 deg at 9 o'clock, growing with the rotation; the mill
    turns counterclockwise as drawn, so 90 deg is 6 o'clock. A sensor angle
    theta is drawn at the mathematical angle 180 deg + theta.
"""

import matplotlib

matplotlib.use("Agg")  # files only, no display: before any module imports pyplot
