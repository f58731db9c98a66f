from glob import glob

from setuptools import find_packages, setup

package_name = 'fm_planner_sim'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=False,
    maintainer='FM-Planner developers',
    maintainer_email='dev@fm-planner.local',
    description='Embedded PX4-compatible vehicle simulator (MAVLink 2 over UDP) with ground truth.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'vehicle = fm_planner_sim.vehicle:main',
            'sim_bench = fm_planner_sim.bench:main',
            'camera = fm_planner_sim.camera_node:main',
            'px4_vehicle = fm_planner_sim.px4_vehicle:main',
        ],
    },
)
