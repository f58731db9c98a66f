from glob import glob

from setuptools import find_packages, setup

package_name = 'fm_planner_bringup'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml') + glob('config/*.xml')),
        ('share/' + package_name + '/launch', glob('launch/*.launch.py')),
    ],
    install_requires=['setuptools'],
    zip_safe=False,
    maintainer='FM-Planner developers',
    maintainer_email='dev@fm-planner.local',
    description='Bringup: MCAP recorder, replayer, recovery and their benchmark.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'recorder = fm_planner_bringup.recorder:main',
            'replayer = fm_planner_bringup.replayer:main',
            'recover = fm_planner_bringup.mcap_recover:main',
            'bench_recorder = fm_planner_bringup.bench_recorder:main',
            'mission = fm_planner_bringup.mission:main',
            'paper_benchmark = fm_planner_bringup.paper_benchmark:main',
            'safety_benchmark = fm_planner_bringup.safety_benchmark:main',
            'record_fixtures = fm_planner_bringup.record_fixtures:main',
        ],
    },
)
