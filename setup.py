# Python package of vehicle_track_dynamics (run analysis), installed by catkin_python_setup().
# Do not run this file directly: catkin calls it.
from setuptools import setup

from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=['vehicle_track_dynamics', 'vehicle_track_dynamics.analysis'],
    package_dir={'': 'src'},
    # simulate's CSV columns, which bag_to_csv reads (written by the csv_columns tool).
    package_data={'vehicle_track_dynamics.analysis': ['csv_columns.json']},
))
