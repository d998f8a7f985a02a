name: SJT-19
material: Toyoura
drainage: undrained
path: cyclic_triaxial
omega_deg: 0.0
e0: null
Dr_pct: 30.0
q_static_kPa: 18.0
q_cyclic_kPa: 30.0
CSR: 0.1
sigma_c_kPa: 150.6
p0_kPa: 149.80905
n_cycles_to_liquefaction: 15.3
original: toyoura_fujian_cyclic_undrained_kugeo/csv/SJT-19.csv (from original/liquefaction_dataset.npz)
conversion: eps_a / 100 (sign convention of the source not stated); cycle = 1/80 per
  sample
source: ku-geo/flow-liquefaction-prediction (MIT, Earth and Resource System Lab, Kyoto
  University)
citation: Real-Time Prediction of the Flow-Liquefaction Instability Point in Cyclic
  Triaxial Tests (ku-geo; citation to be added by the authors)
reserved: false
columns:
- eps_a
- q_kPa
- p_kPa
- u_kPa
- ru
- cycle
