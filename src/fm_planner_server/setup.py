from glob import glob

from setuptools import find_packages, setup

package_name = 'fm_planner_server'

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
    zip_safe=True,
    maintainer='FM-Planner developers',
    maintainer_email='dev@fm-planner.local',
    description='The planner server: plan_path and replanning with planner plugins.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'planner = fm_planner_server.planner_server:main',
        ],
    },
)
