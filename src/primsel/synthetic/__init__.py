"""The synthetic study of paper section V.A: the datasets of Tables I-II and Figure 1.

Modules
-------
datasets   the warped-cost datasets (eq. 18-19) with irrelevant dimensions and dropped edges
figure1    the selection panels of Figure 1
"""

from primsel.synthetic.datasets import SyntheticSpec, make_synthetic

__all__ = ["SyntheticSpec", "make_synthetic"]
