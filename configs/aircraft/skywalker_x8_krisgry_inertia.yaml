# Skywalker X8 as published with Gryte et al., ICUAS 2018 (companion code krisgry/x8, x8_param.mat),
# with the pitch coefficients adjusted to flight experience as in that code, the quadratic drag terms,
# and the Aerosonde-style propeller model (Beard & McLain). Lateral zero terms are zero by symmetry there.
# Inertia: the rough estimate of krisgry/x8 (Jxz > Jy is implausible for this airframe).
# The published trim (krisgry/x8 simX8.m) for this set: V = 18 m/s, h = 200 m with rho = 1.2250 kg/m^3,
# elevator 0.0370 rad, throttle 0.1219, theta = alpha = 0.0308 rad.
# The sources in full, and the two inertia tensors compared: docs/aircraft.md.
format_version: 1
name: skywalker_x8_krisgry_inertia
mass_kg: 3.364
inertia:
  Jx_kgm2: 1.229
  Jy_kgm2: 0.1702
  Jz_kgm2: 0.8808
  Jxz_kgm2: 0.9343
geometry:
  S_m2: 0.75
  b_m: 2.1
  cbar_m: 0.35714
propulsion:
  model: aerosonde
  T_p_N: 10.0            # unused by the aerosonde model; kept for estimators using T = T_p delta_p
  S_prop_m2: 0.1017876
  k_motor_m_s: 40
  C_prop: 1
limits:
  elevon_max_deg: 30
aero:
  model_form: quadratic
  coefficients:
    CL0: 0.0867356
    CLalpha: 4.020328
    CLq: 3.87
    CLde: 0.2780736
    CD0: 0.0197
    CDalpha: 0.0790915
    CDalpha2: 1.05547
    CDde: 0.0
    CDbeta: -0.005843
    CDbeta2: 0.1478119
    CDde2: 0.0633474
    CY0: 0.0
    CYbeta: -0.2238722
    CYp: -0.1373551
    CYr: 0.0838688
    CYda: 0.0432764
    Cl0: 0.0
    Clbeta: -0.0848963
    Clp: -0.404198
    Clr: 0.0555206
    Clda: 0.1201881
    Cm0: 0.02275
    Cmalpha: -0.4629
    Cmq: -1.301237
    Cmde: -0.2292
    Cn0: 0.0
    Cnbeta: 0.0283
    Cnp: 0.0043655
    Cnr: -0.072
    Cnda: -0.00339
