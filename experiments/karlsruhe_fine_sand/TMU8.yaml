name: TMU8
material: Karlsruhe fine sand
drainage: undrained
path: triaxial_extension
omega_deg: 0.0
p0_kPa: 200.384
p0_nominal_kPa: 200.0
e0: 0.853
e0_source: undrained_initial_states.csv (third-party transcription, +-0.0005 at best,
  possibly +-0.01)
original: 'karlsruhe_fine_sand_wichtmann2016/csv/TMU/TMU8.csv (byte copy: original/TMU/TMU8.dat)'
conversion: eps1 / 100; u_kPa = u - u(first row) (excess over the back pressure);
  sigma_1/3 effective; total stresses dropped
source: Karlsruhe fine sand database (Wichtmann & Triantafyllidis), KIT/Ruhr-Univ.
  Bochum
citation: 'Wichtmann T., Triantafyllidis T. (2016). An experimental database for the
  development, calibration and verification of constitutive models for sand with focus
  to cyclic loading: Part I - tests with monotonic loading and stress cycles. Acta
  Geotechnica 11(4):739-761. doi:10.1007/s11440-015-0402-z'
reserved: false
columns:
- eps_a
- u_kPa
- sigma_1_kPa
- sigma_3_kPa
- p_kPa
- q_kPa
