"""The values of the public API's enumerated options.

A module of constants only, so that the command line can build its parser without loading
NumPy or the native module.
"""

#: The values of `reconstruct`'s ``method=``.
METHODS = ("auto", "crust", "cocone", "powercrust")
#: The values of `reconstruct`'s ``holes=``.
HOLES = ("fill", "keep")
#: The values of ``backend=``: "auto" (CGAL when built), "cgal", or SciPy's Qhull.
BACKENDS = ("auto", "cgal", "scipy")
