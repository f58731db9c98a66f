from glob import glob

from setuptools import find_packages, setup

package_name = 'fm_planner_llm'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    package_data={package_name: ['templates/*', 'models/*/*', 'models/*/*/*']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=False,
    maintainer='FM-Planner developers',
    maintainer_email='dev@fm-planner.local',
    description='LLM-guided path planning backends and the planner node.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'dataset = fm_planner_llm.dataset:main',
            'train = fm_planner_llm.train:main',
            'evaluate_llm = fm_planner_llm.evaluate:main',
            'build_tokenizer = fm_planner_llm.tokenizer:main',
            'gguf_export = fm_planner_llm.gguf_export:main',
            'fault_proxy = fm_planner_llm.fault_proxy:main',
            'bench_endpoints = fm_planner_llm.bench_endpoints:main',
        ],
        # Planner backends (plugins by id) served by fm_planner_server.
        'fm_planner.planners': [
            'llm_local = fm_planner_llm.backends.local:LocalLLMPlanner',
            'llm_openai = fm_planner_llm.backends.openai_planner:OpenAIPlanner',
            'vlm_openai = fm_planner_llm.backends.vlm_planner:VLMPlanner',
            # Model-free baselines under the same mask (issue 14): what the mask does alone.
            'corner_random = fm_planner_llm.backends.corner_baselines:CornerRandomPlanner',
            'corner_argmin = fm_planner_llm.backends.corner_baselines:CornerArgminPlanner',
        ],
    },
)
