"""Executable model of JPL memo EM-3455-00-005 (Bayard, 2000).

"First look analysis of IMU propagation errors for Mars Aerocapture
Demonstration": closed-form covariance propagation of attitude (eqs. 1.1-1.5)
and position/velocity (eqs. 1.6-1.7) errors after separation from the orbiter.

Modules
-------
units        named unit constants and spec -> model-parameter conversions
data         load and validate the assumptions in ``data/``
attitude     attitude error covariance, eqs. (1.1)-(1.5)
translation  position/velocity error covariance, eqs. (1.6)-(1.7), 3-D
budget       share of each error term in the variance
verify       independent oracles (Riccati, Van Loan, Monte Carlo)
report       horizon results and their text table; ``python -m nav report``
"""
