<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>feeler</name>
  <version>0.1.0</version>
  <description>
    Header-only C++20 library for self-supervised traversability learning from haptic cues:
    a pan-tilt telescopic antenna labels depth-based object descriptors, recalled later by kNN.
  </description>
  <maintainer email="feeler@example.org">feeler developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>cmake</buildtool_depend>
  <depend>eigen</depend>
  <depend>nanoflann</depend>
  <test_depend>doctest</test_depend>
  <test_depend>benchmark</test_depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
