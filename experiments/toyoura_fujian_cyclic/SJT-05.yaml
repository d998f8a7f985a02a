name: SJT-05
material: Toyoura
drainage: undrained
path: cyclic_triaxial
omega_deg: 0.0
e0: null
Dr_pct: 10.0
q_static_kPa: 18.0
q_cyclic_kPa: 25.0
CSR: 0.0833
sigma_c_kPa: 149.8
p0_kPa: 149.19835
n_cycles_to_liquefaction: 11.3
original: toyoura_fujian_cyclic_undrained_kugeo/csv/SJT-05.csv (from original/liquefaction_dataset.npz)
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
