"""Packages found by their package.xml <name>: in the description's repository and in the
ROS path variables, within bounded walks."""

from pathlib import Path

from robopose.config.packages import PackageIndex, package_name, repository_root


def _package(folder: Path, name: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "package.xml").write_text(
        f'<?xml version="1.0"?>\n<package format="3">\n  <!-- <name>decoy</name> -->\n'
        f"  <name> {name} </name>\n  <version>1.0.0</version>\n</package>\n")
    return folder


def test_a_package_is_found_by_its_name_anywhere_in_its_repository(tmp_path):
    repo = tmp_path / "ws"
    (repo / ".git").mkdir(parents=True)
    top = _package(repo / "src" / "arm" / "desc", "arm_description")
    other = _package(repo / "src" / "third_party" / "grip", "gripper_description")
    index = PackageIndex(top / "urdf", env={})
    assert repository_root(top / "urdf") == repo.resolve()
    assert index.find("gripper_description") == other.resolve()
    assert index.find("arm_description") == top.resolve()
    assert index.find("nowhere") is None


def test_without_a_git_folder_the_root_is_above_the_nearest_package(tmp_path):
    top = _package(tmp_path / "descs" / "arm", "arm_description")
    sibling = _package(tmp_path / "descs" / "grip", "grip")
    (top / "urdf").mkdir()
    assert repository_root(top / "urdf") == (tmp_path / "descs").resolve()
    assert PackageIndex(top / "urdf", env={}).find("grip") == sibling.resolve()


def test_ignored_and_hidden_folders_are_skipped(tmp_path):
    (tmp_path / ".git").mkdir()
    _package(tmp_path / "build" / "x", "skipped_by_marker")
    (tmp_path / "build" / "COLCON_IGNORE").write_text("")
    _package(tmp_path / ".cache" / "y", "skipped_hidden")
    index = PackageIndex(tmp_path, env={})
    assert index.find("skipped_by_marker") is None
    assert index.find("skipped_hidden") is None


def test_the_ros_path_variables(tmp_path):
    start = tmp_path / "alone"
    start.mkdir()
    ros1 = _package(tmp_path / "ros1" / "deep" / "pkg", "from_ros_package_path")
    ament = _package(tmp_path / "install" / "share" / "from_ament", "from_ament")
    colcon = _package(tmp_path / "colcon" / "iso" / "share" / "iso", "iso")
    env = {"ROS_PACKAGE_PATH": str(tmp_path / "ros1"),
           "AMENT_PREFIX_PATH": str(tmp_path / "install"),
           "COLCON_PREFIX_PATH": str(tmp_path / "colcon")}
    index = PackageIndex(start, env=env)
    assert index.find("from_ros_package_path") == ros1
    assert index.find("from_ament") == ament
    assert index.find("iso") == colcon
    assert "ROS_PACKAGE_PATH" in index.searched()


def test_a_broken_or_hostile_manifest_is_skipped(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "package.xml").write_text("<package><name>x</nam")
    (tmp_path / "b").mkdir()
    (tmp_path / "b" / "package.xml").write_text(
        '<!DOCTYPE p [<!ENTITY e "x">]><package><name>&e;</name></package>')
    assert package_name(tmp_path / "a" / "package.xml") is None
    assert package_name(tmp_path / "b" / "package.xml") is None
    assert package_name(_package(tmp_path / "c", "good") / "package.xml") == "good"
