import xml.etree.ElementTree as ET

from setuptools import find_packages, setup

package_name = "parafoil_common"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test", "benchmarks"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    package_data={"": ["*.yaml"]},
    install_requires=["setuptools"],
    zip_safe=True,
    description=ET.parse("package.xml").getroot().findtext("description"),  # one source: the manifest
    license="Apache-2.0",
    tests_require=["pytest"],
)
