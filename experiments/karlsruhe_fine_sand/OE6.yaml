name: OE6
material: Karlsruhe fine sand
drainage: drained
path: oedometric
omega_deg: 0.0
e0: 0.90771
p0_kPa: null
original: 'karlsruhe_fine_sand_wichtmann2016/csv/OE/OE6.csv (byte copy: original/OE/OE6.dat)'
conversion: eps1 / 100
source: Karlsruhe fine sand database (Wichtmann & Triantafyllidis)
citation: 'Wichtmann T., Triantafyllidis T. (2016). An experimental database for the
  development, calibration and verification of constitutive models for sand with focus
  to cyclic loading: Part I - tests with monotonic loading and stress cycles. Acta
  Geotechnica 11(4):739-761. doi:10.1007/s11440-015-0402-z'
reserved: false
columns:
- eps_a
- sigma_1_kPa
- e
