"""The engine below the solvers: foundation laws, the grid operator, the compiled set solvers.

Every driver (static, contact, dynamic, rolling) solves its unilateral foundation and its contact through
this package; nothing here knows about case files, results or plots. Its modules import scipy's LAPACK in the
functions that call it: importing ``scipy.linalg`` takes ~0.35 s, which every command's start-up (and the
explorer's first page) would otherwise pay.
"""
