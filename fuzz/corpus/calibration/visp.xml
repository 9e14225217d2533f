<?xml version="1.0"?>
<root>
  <camera>
    <name>Camera</name>
    <image_width>640</image_width>
    <image_height>480</image_height>
    <model>
      <type>perspectiveProjWithoutDistortion</type>
      <px>617.42</px><py>615.75</py><u0>323.59</u0><v0>248.27</v0>
    </model>
    <model>
      <type>perspectiveProjWithDistortion</type>
      <px>617.42</px><py>615.75</py><u0>323.59</u0><v0>248.27</v0><kud>0.102</kud><kdu>-0.1</kdu>
    </model>
  </camera>
</root>
