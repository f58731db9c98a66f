from glob import glob

from setuptools import find_packages, setup

package_name = 'fm_planner_vision'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml', 'README.md']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=False,
    maintainer='FM-Planner developers',
    maintainer_email='dev@fm-planner.local',
    description='RGB-D obstacle detector (depth segmentation, YOLO ONNX), 3D lifting, tracking.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'obstacle_detector = fm_planner_vision.detector_node:main',
            'bench_detector = fm_planner_vision.bench_detector:main',
            'eval_accuracy = fm_planner_vision.eval_accuracy:main',
        ],
    },
)
