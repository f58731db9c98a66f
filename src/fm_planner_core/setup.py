from glob import glob

from setuptools import find_packages, setup

package_name = 'fm_planner_core'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    package_data={package_name: ['scenarios/*.yaml']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/scenarios', glob(package_name + '/scenarios/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='FM-Planner developers',
    maintainer_email='dev@fm-planner.local',
    description='Pure-Python core of FM-Planner: geometry, scenarios, metrics, planners.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'benchmark_planners = fm_planner_core.benchmark:main',
        ],
        # Planner backends (plugins by id); see fm_planner_core.planning.
        'fm_planner.planners': [
            'astar = fm_planner_core.planners.grid:AStarPlanner',
            'greedy = fm_planner_core.planners.grid:GreedyPlanner',
            'rrt = fm_planner_core.planners.rrt:RRTPlanner',
            'visibility = fm_planner_core.planners.visibility:VisibilityPlanner',
        ],
    },
)
