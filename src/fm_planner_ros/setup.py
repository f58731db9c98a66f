from setuptools import find_packages, setup

package_name = 'fm_planner_ros'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='FM-Planner developers',
    maintainer_email='dev@fm-planner.local',
    description="Shared ROS 2 plumbing of FM-Planner's nodes.",
    license='Apache-2.0',
)
