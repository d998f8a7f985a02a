name: VI_TMD4
material: Toyoura sand (Gs 2.65, e_max 0.977, e_min 0.597)
drainage: drained
path: triaxial_compression
omega_deg: 0.0
sigma_3_kPa: 100.0
p0_kPa: 100.0
e0: 0.831
original: toyoura_verdugo_ishihara1996_drained_wang2026/transcribed_from_ladruno/wang34_Tokyo_TMD4.csv
conversion: strains / 100; sigma_ratio = sigma_1'/sigma_3' as given (absolute stresses
  not in the files)
source: digitised figures (Wang 2026 database, CC-BY-4.0)
citation: Verdugo R., Ishihara K. (1996). The steady state of sandy soils. Soils and
  Foundations 36(2):81-91; Wang H. (2026) Sand Triaxial Test Database, 4TU.ResearchData,
  doi:10.4121/086847a6-ba39-4d66-973b-6b93028c7ad8
reserved: false
columns:
- eps_a
- sigma_ratio
- eps_v
