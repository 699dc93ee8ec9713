import xml.etree.ElementTree as ET
from glob import glob

from setuptools import find_packages, setup

package_name = "parafoil_guidance"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test", "benchmarks"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", glob("config/*")),
    ],
    package_data={"": ["*.yaml"]},
    install_requires=["setuptools"],
    zip_safe=True,
    description=ET.parse("package.xml").getroot().findtext("description"),  # one source: the manifest
    license="Apache-2.0",
    tests_require=["pytest"],
    entry_points={
        "console_scripts": [
            "plan = parafoil_guidance.plan_cli:main",
            "guidance_node = parafoil_guidance.node:main",
            "em_node = parafoil_guidance.node:main_em",
        ],
    },
)
