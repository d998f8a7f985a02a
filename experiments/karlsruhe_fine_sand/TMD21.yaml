name: TMD21
material: Karlsruhe fine sand (d50 = 0.14 mm, Cu = 1.5, Gs = 2.65, e_max = 1.054,
  e_min = 0.677)
drainage: drained
path: triaxial_compression
omega_deg: 0.0
p0_kPa: 49.46086217
e0: 0.732817483
original: 'karlsruhe_fine_sand_wichtmann2016/csv/TMD/TMD21.csv (byte copy: original/TMD/TMD21.dat)'
conversion: strains / 100 (percent to fraction); eps3 -> eps_r; columns epsq, eta
  dropped (derived)
source: Karlsruhe fine sand database (Wichtmann & Triantafyllidis), KIT/Ruhr-Univ.
  Bochum
citation: 'Wichtmann T., Triantafyllidis T. (2016). An experimental database for the
  development, calibration and verification of constitutive models for sand with focus
  to cyclic loading: Part I - tests with monotonic loading and stress cycles. Acta
  Geotechnica 11(4):739-761. doi:10.1007/s11440-015-0402-z'
reserved: false
columns:
- eps_a
- eps_v
- eps_r
- e
- q_kPa
- p_kPa
