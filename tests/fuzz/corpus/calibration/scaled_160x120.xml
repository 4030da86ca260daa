<?xml version="1.0"?>
<opencv_storage>
<image_width>160</image_width>
<image_height>120</image_height>
<M1 type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    1.3393477738250434e+02 0. 8.5587900054624981e+01 0.
    1.3389536351850464e+02 5.8757920749022361e+01 0. 0. 1.</data></M1>
<D1 type_id="opencv-matrix">
  <rows>1</rows>
  <cols>5</cols>
  <dt>d</dt>
  <data>
    -2.6475976873347440e-01 -4.7825711919047137e-02
    1.7807024425870977e-03 -2.9004462385489764e-04
    2.4363528356646272e-01</data></D1>
<M2 type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    1.3489697504613878e+02 0. 8.2053787338042483e+01 0.
    1.3477137172002386e+02 6.2205620000876806e+01 0. 0. 1.</data></M2>
<D2 type_id="opencv-matrix">
  <rows>1</rows>
  <cols>5</cols>
  <dt>d</dt>
  <data>
    -2.8014778322996337e-01 9.8540972283273950e-02
    -4.1976803666695148e-04 1.0453466753738321e-03
    -1.2093288064859353e-02</data></D2>
<R type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    9.9998776389106492e-01 3.8271874437052476e-03 3.1344384534551413e-03
    -3.8128355146741775e-03 9.9998227923321104e-01
    -4.5720350928721981e-03 -3.1518809441018975e-03
    4.5600280506988642e-03 9.9998463577731589e-01</data></R>
<T type_id="opencv-matrix">
  <rows>3</rows>
  <cols>1</cols>
  <dt>d</dt>
  <data>
    -3.3378804493531193e+00 3.8551510650754267e-02
    -3.1305922708363355e-04</data></T>
</opencv_storage>
