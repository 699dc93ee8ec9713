"""ament_python package: metadata in setup.cfg, description from package.xml (one source each)."""
import xml.etree.ElementTree as ET

from setuptools import setup

setup(description=ET.parse("package.xml").getroot().findtext("description"))
