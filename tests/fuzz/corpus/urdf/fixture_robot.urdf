<robot name="fixture"/>
