import xml.etree.ElementTree as ET
from glob import glob

from setuptools import find_packages, setup

package_name = "parafoil_bringup"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test", "benchmarks"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", glob("config/*")),
        ("share/" + package_name + "/launch", glob("launch/*.launch.py")),
    ],
    package_data={"": ["*.yaml"]},
    install_requires=["setuptools"],
    zip_safe=True,
    description=ET.parse("package.xml").getroot().findtext("description"),  # one source: the manifest
    license="Apache-2.0",
    tests_require=["pytest"],
    entry_points={
        "console_scripts": [
            "land = parafoil_bringup.land:main",
            "montecarlo = parafoil_bringup.montecarlo:main",
            "recorder = parafoil_bringup.recorder:main",
            "replay = parafoil_bringup.replay:main",
            "report = parafoil_bringup.report:main",
        ],
    },
)
