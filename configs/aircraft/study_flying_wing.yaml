# The study's flying wing (docs/method.md §2): geometry and mass of the study platform, the wind-tunnel
# coefficients the study tabulates (Skywalker X8 data), and the damping derivatives and inertia that the
# study leaves open, taken from the published Skywalker X8 model.
# Sources:
#   [M]  Cheng, Ma, Fu, Tao, Guo, "Onboard Wind Estimation for Small UAVs Equipped with Low-Cost
#        Sensors: An Aerodynamic Model-Integrated Filtering Approach": coefficient table and geometry
#   [G]  Gryte et al., "Aerodynamic modeling of the Skywalker X8 fixed-wing UAV", ICUAS 2018,
#        companion code krisgry/x8, x8_param.mat (damping derivatives)
#   [F]  rukleiven/fcat, skywalker8.py (NTNU): inertia (preferred over [G], whose Jxz > Jy is implausible)
# The sources in full, and this set beside the Skywalker X8 files: docs/aircraft.md.
format_version: 1
name: study_flying_wing
mass_kg: 4.00            # [M]
inertia:                 # [F]
  Jx_kgm2: 0.335
  Jy_kgm2: 0.140
  Jz_kgm2: 0.400
  Jxz_kgm2: -0.031
geometry:                # [M]
  S_m2: 0.75
  b_m: 2.10
  cbar_m: 0.42
propulsion:
  model: linear          # T = T_p delta_p (docs/method.md §2)
  # T_p is left open by the source. 10 N puts the 16.8 m/s trim throttle near 0.4 (drag about 4 N),
  # leaving headroom for the autopilot in climbs and gusts.
  T_p_N: 10.0
limits:
  elevon_max_deg: 30
aero:
  model_form: linear
  coefficients:
    CL0: 0.0867          # [M]
    CLalpha: 4.02        # [M] per rad
    CLq: 3.87            # [G]
    CLde: 0.278          # [M]
    CD0: 0.0197          # [M]
    CDalpha: 0.0791      # [M]
    CDalpha2: 0.0        # [M] optional alpha^2 term, default 0
    CDde: 0.0633         # [M]
    CY0: 0.00316         # [M]
    CYbeta: -0.224       # [M]
    CYp: -0.1373551      # [G]
    CYr: 0.0838688       # [G]
    CYda: 0.0433         # [M]
    Cl0: 0.00413         # [M]
    Clbeta: -0.0849      # [M]
    Clp: -0.404198       # [G]
    Clr: 0.0555206       # [G]
    Clda: 0.12           # [M]
    Cm0: 0.0302          # [M] wind tunnel
    Cmalpha: -0.126      # [M] wind tunnel
    Cmq: -1.3012370      # [G]
    Cmde: -0.206         # [M] wind tunnel
    Cn0: -0.000471       # [M]
    Cnbeta: 0.0283       # [M]
    Cnp: 0.0043655       # [G]
    Cnr: -0.072          # [G] (XFLR value scaled by 6 in [G])
    Cnda: -0.00339       # [M]
