from glob import glob

from setuptools import find_packages, setup

package_name = 'fm_planner_exec'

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
    description='MAVLink offboard executor (PX4 state machine, path follower, safety).',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'executor = fm_planner_exec.executor_node:main',
            'bench_rates = fm_planner_exec.bench_rates:main',
            'bench_px4 = fm_planner_exec.bench_px4:main',
        ],
    },
)
